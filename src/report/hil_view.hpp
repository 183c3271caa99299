#pragma once
// What the report shows of a `helmcal hil` run (docs/hil.md), from hil.csv and hil.json: the
// applied sets as a playback's updates (the field asked, the reference while it was held, the
// sensor), so the playback's figures draw them, and the session's figures.
#include <optional>
#include <string>
#include <vector>

#include "report/playback_view.hpp"
#include "runfolder/hil_file.hpp"

namespace helmcal::report {

struct HilView {
  std::optional<runfolder::HilFile> summary;  // hil.json
  // The applied sets with a reference and a sensor sample while held, as updates: t_s is when
  // each was applied; target and commanded are the field asked (the fixture frame is the coil
  // frame, the satellite in its initial orientation).
  PlaybackView traces;
  long rows = 0;        // sets in hil.csv
  long applied = 0;
  long refused = 0;
  std::vector<std::string> notes;
};

// Empty when the folder has no hil.csv. A file that cannot be read is a note, not an error.
std::optional<HilView> load_hil_view(const std::string& run_dir);

}  // namespace helmcal::report

#pragma once
// What `helmcal run --resume DIR` and `helmcal play --resume DIR` take from the run folder when the
// command line does not give it: the copies the run started with (procedure.yaml, lab.yaml, and
// play's profile.csv) and the paths run.json recorded for the originals. A copy's relative paths
// (a playback profile, a register map preset) are those of its original, so they are resolved from
// the original's folder first, then from the run folder.
#include <string>

#include "sequencer/procedure.hpp"

namespace helmcal::app {

struct RunFolderCopies {
  std::string run_dir;
  std::string procedure_copy;  // <dir>/procedure.yaml
  std::string config_copy;     // <dir>/lab.yaml
  std::string procedure_path;  // the original's, as run.json records it; empty without run.json
  std::string config_path;     // likewise
};

// Throws InputError (exit 2) for a folder that does not exist or lacks a copy, naming the file
// and the full form of `command` ("run", "play") that still resumes it.
RunFolderCopies read_run_folder_copies(const std::string& run_dir, const std::string& command);

// The procedure the run started with, parsed from its copy under the original's path (messages
// and run.json keep naming it), or under the copy's when the files it names are only found there.
sequencer::Procedure procedure_from_copy(const RunFolderCopies& copies, bool earth_field_given = false);

struct ResumedConfig {
  std::string path;    // the file read and opened
  std::string origin;  // set when `path` is the copy: the original, whose folder comes first
};

// The original config while its text is still the copy's (it opens exactly as it did); else the
// copy, with the original as its origin (hardware::load_lab_config).
ResumedConfig config_from_copy(const RunFolderCopies& copies);

}  // namespace helmcal::app

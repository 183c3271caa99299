#pragma once
// Everything the run report shows, gathered from a run folder through the run folder's typed
// files (src/runfolder). Every part is optional: a failed or partial run, or `helmcal calibrate`'s
// output folder, has only some of the files, and the report then says what is missing or
// unreadable instead of failing. A file whose shape is not the one helmcal writes is a note, so a
// renamed key shows in the report (and fails tests/runfolder), never drops a section silently.
#include <optional>
#include <string>
#include <vector>

#include "calibration/result.hpp"
#include "report/figure_ambient.hpp"
#include "report/method_points.hpp"
#include "report/hil_view.hpp"
#include "report/playback_view.hpp"
#include "report/point_errors.hpp"
#include "runfolder/alignment_file.hpp"
#include "runfolder/combine_file.hpp"
#include "runfolder/earth_field_file.hpp"
#include "runfolder/run_file.hpp"
#include "runfolder/self_test_file.hpp"
#include "runfolder/sensors_file.hpp"

namespace helmcal::report {

// One sensor of a campaign of several (sensors.json and sensors/NAME/): its place and its fits.
struct SensorView {
  runfolder::SensorEntry entry;
  std::optional<calibration::CalibrationReport> calibration;  // sensors/NAME/calibration.json
  std::optional<runfolder::SelfTestFile> self_test;
};

struct RunView {
  std::string run_dir;
  std::optional<runfolder::RunFile> run;
  std::optional<runfolder::EarthFieldFile> earth_field;
  std::optional<calibration::CalibrationReport> calibration;  // calibration.json
  std::optional<runfolder::CombineFile> combine;
  std::optional<runfolder::SelfTestFile> self_test;
  std::optional<PlaybackView> playback;        // a playback run (playback.csv)
  std::optional<HilView> hil;                  // a hil run (hil.csv)
  std::vector<PointError> points;             // from dataset.csv and the constants
  // Every method's errors on the same points; only when calibration.json has vector or ellipsoid.
  std::vector<MethodPoint> method_points;
  bool dataset_present = false;
  // sensors.json: the campaign's sensors, the primary first (empty for a one-sensor run at the
  // centre); coil_geometry as described there.
  std::vector<SensorView> sensors;
  std::string coil_geometry;
  std::optional<runfolder::AlignmentFile> alignment;  // alignment.json: two or more vector fits
  AmbientSeries ambient;                      // measurements.csv's ambient change (with a monitor)
  std::vector<std::string> notes;             // what is missing or unreadable, for the reader
};

// Reads the run folder. Throws InputError when `run_dir` is not a folder; a missing or unreadable
// file inside it becomes a note.
RunView load_run_view(const std::string& run_dir);

}  // namespace helmcal::report

#pragma once
// Everything the run report shows, gathered from a run folder. Every part is optional: a failed or
// partial run, or `helmcal calibrate`'s output folder, has only some of the files, and the report
// then says what is missing instead of failing.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "calibration/result.hpp"
#include "report/point_errors.hpp"

namespace helmcal::report {

struct RunView {
  std::string run_dir;
  std::optional<nlohmann::json> run;          // run.json
  std::optional<nlohmann::json> earth_field;  // earth_field.json
  std::optional<calibration::CalibrationReport> calibration;  // calibration.json
  std::optional<nlohmann::json> calibration_json;  // the same file, raw, for the extra keys
  std::optional<nlohmann::json> combine;      // combine.json
  std::optional<nlohmann::json> self_test;    // self_test.json
  std::vector<PointError> points;             // from dataset.csv and the constants
  bool dataset_present = false;
  std::vector<std::string> notes;             // what is missing or unreadable, for the reader
};

// Reads the run folder. Throws InputError when `run_dir` is not a folder; a missing or unreadable
// file inside it becomes a note.
RunView load_run_view(const std::string& run_dir);

}  // namespace helmcal::report

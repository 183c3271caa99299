#pragma once
// The coverage map of a resumed run: the points recorded before the resume, read back from the
// run folder's measurements.csv, so the page shows the whole campaign and not only what this
// process measured.
#include <string>

#include <nlohmann/json.hpp>

namespace helmcal::live {

// One entry per recorded point and sensor, in file order, as LiveState keeps coverage: `sweep`,
// `sensor` (the rows' sensor column: "sensor" in a one-sensor run), `target_ut` (the sensor-frame
// target) and `measured_ut` (the mean of that sensor's valid, unsaturated samples of the point). Rows it cannot read are skipped: the file is the sequencer's own, and a torn last line
// after a crash is expected. A missing file gives an empty list.
nlohmann::json coverage_from_measurements(const std::string& measurements_csv);

// The event that puts that list on the page: {"type": "coverage", "coverage": [...]}.
nlohmann::json resumed_coverage_event(const std::string& run_dir);

}  // namespace helmcal::live

#pragma once
// calibrate: the scalar fit of the dataset, and with `method: vector` or `all` the vector and
// ellipsoid methods beside it. Plain computation on the recorded data: on resume it runs again.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "calibration/calibration_options.hpp"
#include "calibration/combine.hpp"
#include "calibration/result.hpp"
#include "sequencer/procedure.hpp"

namespace helmcal::sequencer {

struct CalibrateOutcome {
  calibration::CalibrationReport report;  // calibration.json
  std::vector<std::string> notes;          // a method that could not be computed, and why
};

// A method other than the scalar fit that cannot run is a note; the scalar result still stands.
CalibrateOutcome calibrate_dataset(const CalibrateStep& step, const std::vector<calibration::CombinedSample>& dataset,
                                   const std::map<Orientation, calibration::OrientationSweep>& sweeps,
                                   const calibration::CalibrationOptions& options);

// Without a combine step the dataset is the last sweep before step `index` as it is, in the
// sensor frame; none when no sweep ran.
std::optional<std::vector<calibration::CombinedSample>> last_sweep_dataset(
    const Procedure& procedure, int index, const std::map<Orientation, calibration::OrientationSweep>& sweeps);

}  // namespace helmcal::sequencer

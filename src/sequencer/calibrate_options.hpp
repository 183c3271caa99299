#pragma once
// The fit options a procedure asks for: a calibrate step's own; for combine, which compares the
// averages with a fit, those of the calibrate step after it (what the dataset will be fitted
// with anyway), or the solver's defaults.
#include <optional>

#include "calibration/calibration_options.hpp"
#include "sequencer/procedure.hpp"

namespace helmcal::sequencer {

calibration::CalibrationOptions calibration_options(const std::optional<CalibrateStep>& step, double field_ut);

// The applied field's magnitude: the first sweep's field_ut (60 uT without a sweep).
double sweep_field_ut(const Procedure& procedure);

std::optional<CalibrateStep> calibrate_step_after(const Procedure& procedure, int index);

}  // namespace helmcal::sequencer

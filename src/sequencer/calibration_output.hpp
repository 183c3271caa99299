#pragma once
// calibration.json of a run. Delegates to the report module's writer (the one format every tool
// reads); until that lands, a minimal JSON of the same key names.
#include <string>

#include "calibration/result.hpp"

namespace helmcal::sequencer {

void write_calibration_output(const std::string& path, const calibration::CalibrationReport& report);

}  // namespace helmcal::sequencer

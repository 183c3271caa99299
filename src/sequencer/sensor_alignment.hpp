#pragma once
// After every sensor's calibration: how the sensors with a vector fit are rotated against each
// other (calibration/relative_alignment.hpp), with the residual between their corrected fields at
// every point both measured. Pure computation on the recorded sweeps and the fits.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "calibration/result.hpp"
#include "runfolder/alignment_file.hpp"
#include "sequencer/step_context.hpp"

namespace helmcal::sequencer {

// `reports` in the campaign's sensor order. Nothing when fewer than two have a vector fit.
std::optional<runfolder::AlignmentFile> align_sensors(
    const std::vector<std::pair<std::string, calibration::CalibrationReport>>& reports,
    const std::map<std::string, SensorSweeps>& sweeps);

}  // namespace helmcal::sequencer

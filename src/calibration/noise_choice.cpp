#include "calibration/noise_choice.hpp"

namespace helmcal::calibration {

NoiseChoice choose_noise(const CalibrationOptions& options, const PreparedData& data) {
  if (options.noise_ut) return {*options.noise_ut, "option"};
  if (data.repeat_noise_ut && *data.repeat_noise_ut > 0.0 && data.repeat_noise_dof >= 30)
    return {*data.repeat_noise_ut, "repeats"};
  return {};
}

}  // namespace helmcal::calibration

#include "calibration/noise_choice.hpp"

#include <cmath>

namespace helmcal::calibration {

NoiseChoice choose_noise(const CalibrationOptions& options, const PreparedData& data) {
  if (options.noise_ut) return {*options.noise_ut, "option"};
  if (data.repeat_noise_ut && *data.repeat_noise_ut > 0.0 && data.repeat_noise_dof >= kMinRepeatNoiseDof)
    return {*data.repeat_noise_ut, "repeats"};
  // The floor's model is isotropic noise: the rms of the axes keeps the total noise power.
  if (data.stream_noise_ut) return {std::sqrt(data.stream_noise_ut->squaredNorm() / 3.0), "stream"};
  return {};
}

}  // namespace helmcal::calibration

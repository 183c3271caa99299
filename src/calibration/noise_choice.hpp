#pragma once
// Which per-axis sensor noise the noise floors use: the option, else the scatter of repeats within
// points when it has at least 30 degrees of freedom (then good to about 13 %), else the second
// differences of a stream (stream_noise.hpp: the rms over the three axes), else the datasheet.
#include <string>

#include "calibration/calibration_options.hpp"
#include "calibration/preprocess.hpp"

namespace helmcal::calibration {

struct NoiseChoice {
  double sigma_ut = kDatasheetNoiseUt;
  std::string source = "datasheet";  // "option", "repeats", "stream" or "datasheet"
};

NoiseChoice choose_noise(const CalibrationOptions& options, const PreparedData& data);

}  // namespace helmcal::calibration

#include "calibration/noise_floor.hpp"

#include <cmath>

#include "calibration/model_gradient.hpp"

namespace helmcal::calibration {

double noise_floor_ut(const Constants& k, const std::vector<Vec3>& raw_normalised,
                      const std::vector<int>& samples_per_point, double noise_ut, int parameters) {
  const std::size_t n = raw_normalised.size();
  if (n == 0 || static_cast<int>(n) <= parameters) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double g = scalar_noise_gain(k, raw_normalised[i]);
    const int samples = i < samples_per_point.size() ? samples_per_point[i] : 1;
    sum += g * g / std::max(1, samples);
  }
  const double dn = static_cast<double>(n);
  return noise_ut * std::sqrt(sum / dn * (dn - parameters) / dn);
}

}  // namespace helmcal::calibration

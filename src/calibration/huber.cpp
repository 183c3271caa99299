#include <algorithm>
#include <cmath>

#include "calibration/solvers.hpp"

namespace helmcal::calibration {

std::vector<double> huber_weights(const std::vector<double>& residuals, double k) {
  std::vector<double> w(residuals.size(), 1.0);
  if (residuals.empty()) return w;
  std::vector<double> tmp = residuals;
  const auto mid = tmp.begin() + static_cast<std::ptrdiff_t>(tmp.size() / 2);
  std::nth_element(tmp.begin(), mid, tmp.end());
  const double median = *mid;
  for (double& v : tmp) v = std::abs(v - median);
  std::nth_element(tmp.begin(), mid, tmp.end());
  // 1.4826 MAD estimates the std of a normal distribution; outliers barely move it.
  const double scale = 1.4826 * *mid;
  if (!(scale > 0.0)) return w;
  const double threshold = k * scale;
  for (std::size_t i = 0; i < residuals.size(); ++i) {
    const double a = std::abs(residuals[i] - median);
    if (a > threshold) w[i] = threshold / a;
  }
  return w;
}

}  // namespace helmcal::calibration

#include "calibration/stream_noise.hpp"

#include <algorithm>
#include <cmath>

namespace helmcal::calibration {

namespace {

double median_in_place(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::optional<Vec3> stream_noise_ut(const std::vector<Vec3>& x, double field_ut) {
  if (x.size() < kStreamMinRows || !(field_ut > 0.0)) return std::nullopt;
  const std::size_t n = x.size();
  std::vector<double> work(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) work[i] = (x[i + 1] - x[i]).norm();
  if (!(median_in_place(work) <= kStreamMaxStep * field_ut)) return std::nullopt;
  work.resize(n - 2);
  Vec3 sigma;
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t i = 1; i + 1 < n; ++i)
      work[i - 1] = x[i - 1](axis) - 2.0 * x[i](axis) + x[i + 1](axis);
    const double median = median_in_place(work);
    for (double& d : work) d = std::abs(d - median);
    sigma(axis) = 1.4826 * median_in_place(work) / std::sqrt(6.0);
  }
  if (!sigma.allFinite() || !(sigma.maxCoeff() > 0.0)) return std::nullopt;
  return sigma;
}

}  // namespace helmcal::calibration

#include "calibration/error_stats.hpp"

#include <algorithm>
#include <cmath>

namespace helmcal::calibration {

ErrorStats error_stats(const std::vector<double>& deltas, double field_ut) {
  ErrorStats s;
  if (deltas.empty()) return s;
  const auto [lo, hi] = std::minmax_element(deltas.begin(), deltas.end());
  s.delta_min = *lo;
  s.delta_max = *hi;
  double sum = 0.0;
  for (double d : deltas) sum += d;
  const double mean = sum / static_cast<double>(deltas.size());
  double sq = 0.0;
  for (double d : deltas) sq += (d - mean) * (d - mean);
  s.pp_ut = (s.delta_max - s.delta_min) * field_ut;
  s.std_ut = std::sqrt(sq / static_cast<double>(deltas.size())) * field_ut;
  s.mean_ut = mean * field_ut;
  return s;
}

std::vector<double> magnitude_deltas(const std::vector<Vec3>& normalised) {
  std::vector<double> d;
  d.reserve(normalised.size());
  for (const Vec3& v : normalised) d.push_back(v.norm() - 1.0);
  return d;
}

}  // namespace helmcal::calibration

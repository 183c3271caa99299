#pragma once
// The nearest-rank percentile of a list of values (q in 0..1; 0 for an empty list): the figures
// of timing and latency (playback.json, hil.json, the report).
#include <algorithm>
#include <cmath>
#include <vector>

namespace helmcal {

inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(i == 0 ? 0 : i - 1, v.size() - 1)];
}

}  // namespace helmcal

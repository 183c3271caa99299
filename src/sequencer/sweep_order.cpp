#include "sequencer/sweep_order.hpp"

#include <limits>

namespace helmcal::sequencer {

std::vector<long> nearest_neighbour_order(const std::vector<hardware::Vec3>& d) {
  const std::size_t n = d.size();
  std::vector<long> order;
  if (n == 0) return order;
  std::vector<bool> used(n, false);
  std::size_t at = 0;
  used[0] = true;
  order.push_back(0);
  for (std::size_t k = 1; k < n; ++k) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t next = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (used[j]) continue;
      const double dist = (d[j] - d[at]).squaredNorm();
      if (dist < best) {
        best = dist;
        next = j;
      }
    }
    used[next] = true;
    order.push_back(static_cast<long>(next));
    at = next;
  }
  return order;
}

}  // namespace helmcal::sequencer

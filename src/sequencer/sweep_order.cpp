#include "sequencer/sweep_order.hpp"

#include <limits>
#include <map>

#include "calibration/earth_field.hpp"
#include "hardware/orientation.hpp"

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

namespace {

// The bit of each relayed channel whose current is negative (zero counts as positive: the driver
// switches no relay for it).
unsigned sign_group(const hardware::Vec3& current_a, const std::array<bool, 3>& relayed) {
  unsigned group = 0, bit = 0;
  for (int i = 0; i < 3; ++i) {
    if (!relayed[static_cast<std::size_t>(i)]) continue;
    if (current_a(i) < 0) group |= 1u << bit;
    ++bit;
  }
  return group;
}

// The ramp from a to b takes as long as its largest channel change.
double ramp_distance(const hardware::Vec3& a, const hardware::Vec3& b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace

std::vector<long> relay_aware_order(const std::vector<hardware::Vec3>& currents_a, const std::array<bool, 3>& relayed) {
  unsigned bits = 0;
  for (bool r : relayed) bits += r ? 1 : 0;
  std::map<unsigned, std::vector<std::size_t>> groups;
  for (std::size_t p = 0; p < currents_a.size(); ++p) groups[sign_group(currents_a[p], relayed)].push_back(p);

  std::vector<long> order;
  order.reserve(currents_a.size());
  hardware::Vec3 at = hardware::Vec3::Zero();
  for (unsigned k = 0; k < (1u << bits); ++k) {
    const unsigned gray = k ^ (k >> 1);
    auto it = groups.find(gray);
    if (it == groups.end()) continue;
    std::vector<std::size_t>& left = it->second;
    while (!left.empty()) {
      std::size_t best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < left.size(); ++j) {
        const double d = ramp_distance(currents_a[left[j]], at);
        if (d < best_d) {
          best_d = d;
          best = j;
        }
      }
      const std::size_t next = left[best];
      left.erase(left.begin() + static_cast<long>(best));
      order.push_back(static_cast<long>(next));
      at = currents_a[next];
    }
  }
  return order;
}

std::vector<long> sweep_visit_order(const SweepStep& step, const std::vector<hardware::Vec3>& directions,
                                    const hardware::Mat3& matrix_ut_per_a, const hardware::Vec3& earth_field_ut,
                                    const std::array<bool, 3>& relayed) {
  if (!step.nearest_neighbour_order) {
    std::vector<long> order;
    for (long p = 0; p < static_cast<long>(directions.size()); ++p) order.push_back(p);
    return order;
  }
  if (!relayed[0] && !relayed[1] && !relayed[2]) return nearest_neighbour_order(directions);
  const hardware::Mat3 r = hardware::rotation(step.orientation);
  std::vector<hardware::Vec3> currents_a;
  currents_a.reserve(directions.size());
  for (const hardware::Vec3& d : directions) {
    currents_a.push_back(calibration::compensation_currents_a(matrix_ut_per_a, earth_field_ut, r * (step.field_ut * d)));
  }
  return relay_aware_order(currents_a, relayed);
}

std::array<bool, 3> relayed_channels(const SupplyFigures& supply) {
  std::array<bool, 3> out{false, false, false};
  for (std::size_t i = 0; i < 3; ++i) out[i] = supply.polarity_link[i] >= 0;
  return out;
}

}  // namespace helmcal::sequencer


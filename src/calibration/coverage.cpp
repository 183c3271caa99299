#include "calibration/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "calibration/sphere_points.hpp"

namespace helmcal::calibration {

namespace {

// The unit directions sorted into the cells of a cube map: the face of the largest component,
// then a kSide x kSide grid of the other two divided by it (no trigonometry per direction).
class DirectionCells {
 public:
  static constexpr int kSide = 16;
  explicit DirectionCells(const std::vector<Vec3>& unit) : first_(6 * kSide * kSide + 1, 0) {
    std::vector<int> cell(unit.size());
    for (std::size_t i = 0; i < unit.size(); ++i) {
      cell[i] = cell_of(unit[i]);
      ++first_[static_cast<std::size_t>(cell[i]) + 1];
    }
    for (std::size_t c = 1; c < first_.size(); ++c) first_[c] += first_[c - 1];
    sorted_.resize(unit.size());
    std::vector<std::size_t> next(first_.begin(), first_.end() - 1);
    for (std::size_t i = 0; i < unit.size(); ++i) sorted_[next[static_cast<std::size_t>(cell[i])]++] = unit[i];
  }
  // Whether a direction in `centre`'s own cell has a dot product with it of at least `dot`.
  bool has_one_within(const Vec3& centre, double dot) const {
    const auto c = static_cast<std::size_t>(cell_of(centre));
    for (std::size_t i = first_[c]; i < first_[c + 1]; ++i)
      if (centre.dot(sorted_[i]) >= dot) return true;
    return false;
  }

 private:
  static int cell_of(const Vec3& u) {
    int axis = 0;
    u.cwiseAbs().maxCoeff(&axis);
    const int face = 2 * axis + (u(axis) < 0.0 ? 1 : 0);
    const double a = u((axis + 1) % 3) / std::abs(u(axis)), b = u((axis + 2) % 3) / std::abs(u(axis));
    const auto index = [](double t) { return std::clamp(static_cast<int>((t + 1.0) * 0.5 * kSide), 0, kSide - 1); };
    return (face * kSide + index(a)) * kSide + index(b);
  }
  std::vector<std::size_t> first_;  // cell c holds sorted_[first_[c] .. first_[c + 1])
  std::vector<Vec3> sorted_;
};

}  // namespace

Coverage coverage(const std::vector<Vec3>& directions) {
  std::vector<Vec3> unit;
  unit.reserve(directions.size());
  for (const Vec3& d : directions)
    if (d.allFinite() && d.norm() > 0.0) unit.push_back(d.normalized());
  Coverage c;
  c.directions = unit.size();
  if (unit.empty()) return c;
  static const std::vector<Vec3> candidates = equal_area_points(2000);
  static const std::vector<Vec3> cells = equal_area_points(kCoverageCells);
  // The largest empty cap: the candidate centre farthest from its nearest direction. A centre
  // with a direction nearer than the worst so far cannot be the answer, so its scan stops there
  // (the points come shuffled, so that is soon). Sooner still: the directions in the centre's own
  // cube-map cell are looked at first, and one of them within the worst so far settles it. On
  // 10^5 directions the shuffled scan alone still took a few thousand dot products per centre
  // (12 % of `helmcal calibrate` on 10^5 one-sample points, perf). Only a centre that the cell
  // does not settle is scanned as before, so the answer is the same to the bit (a maximum of the
  // same dot products).
  const DirectionCells by_cell(unit);
  double worst_nearest_dot = 2.0;
  for (const Vec3& centre : candidates) {
    if (by_cell.has_one_within(centre, worst_nearest_dot)) continue;
    double nearest = -1.0;
    for (const Vec3& u : unit) {
      nearest = std::max(nearest, centre.dot(u));
      if (nearest >= worst_nearest_dot) break;
    }
    worst_nearest_dot = std::min(worst_nearest_dot, nearest);
  }
  c.largest_empty_cap_deg = std::acos(std::clamp(worst_nearest_dot, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  // Each direction's nearest cell. Once every cell is hit no direction can change the answer, so
  // the scan stops: on a full sphere that is after a few hundred of 10^5 samples (scanning them
  // all was about 6 % of calibrate()'s time).
  std::vector<char> hit(cells.size(), 0);
  std::size_t cells_hit = 0;
  for (const Vec3& u : unit) {
    std::size_t best = 0;
    double best_dot = cells[0].dot(u);
    for (std::size_t i = 1; i < cells.size(); ++i) {
      const double d = cells[i].dot(u);
      if (d > best_dot) {
        best_dot = d;
        best = i;
      }
    }
    if (!hit[best]) {
      hit[best] = 1;
      if (++cells_hit == cells.size()) break;
    }
  }
  c.grid_fraction = static_cast<double>(cells_hit) / static_cast<double>(cells.size());
  return c;
}

double required_grid_fraction(const Coverage& c) {
  const double reachable = static_cast<double>(std::min(c.directions, kCoverageCells));
  return kMinGridFraction * reachable / static_cast<double>(kCoverageCells);
}

std::string coverage_problem(const Coverage& c) {
  const double need = required_grid_fraction(c);
  if (c.directions > 0 && c.largest_empty_cap_deg <= kMaxEmptyCapDeg && c.grid_fraction >= need)
    return {};
  return fmt::format(
      "the points do not cover the sphere: a cap of {:.0f} deg radius holds no point (limit {:.0f}) "
      "and they reach {:.0f} % of an equal-area grid (need {:.0f} %); a fit on part of the sphere "
      "cannot tell scale from offset. Measure more fixture orientations or a wider sweep",
      c.largest_empty_cap_deg, kMaxEmptyCapDeg, 100.0 * c.grid_fraction, 100.0 * need);
}

}  // namespace helmcal::calibration

#include "calibration/preprocess.hpp"

#include <cmath>
#include <numeric>
#include <random>
#include <unordered_map>

namespace helmcal::calibration {

std::vector<std::size_t> seeded_permutation(std::size_t n, std::uint64_t seed) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng(seed);
  for (std::size_t i = n; i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng() % i);  // bias < 2^-40 for any real n
    std::swap(order[i - 1], order[j]);
  }
  return order;
}

namespace {

struct Group {
  Vec3 sum = Vec3::Zero();
  Vec3 applied_sum = Vec3::Zero();
  int applied_count = 0;
  std::vector<Vec3> members;  // kept for the within-point scatter
};

bool finite(const Vec3& v) { return v.allFinite(); }

}  // namespace

PreparedData prepare(const std::vector<Sample>& samples, double field_ut, std::uint64_t seed) {
  PreparedData out;
  std::vector<Group> groups;
  std::unordered_map<long, std::size_t> index_of_point;
  for (const Sample& s : samples) {
    if (s.overflow) {
      ++out.rejected_overflow;
      continue;
    }
    if (!finite(s.reading_ut) || (s.applied_ut && !finite(*s.applied_ut))) {
      ++out.rejected_non_finite;
      continue;
    }
    ++out.rows_used;
    std::size_t g;
    if (s.point < 0) {
      g = groups.size();
      groups.emplace_back();
    } else {
      auto [it, inserted] = index_of_point.try_emplace(s.point, groups.size());
      if (inserted) groups.emplace_back();
      g = it->second;
    }
    Group& group = groups[g];
    group.sum += s.reading_ut;
    group.members.push_back(s.reading_ut);
    if (s.applied_ut) {
      group.applied_sum += *s.applied_ut;
      ++group.applied_count;
    }
  }

  double scatter_sum = 0.0;
  int scatter_dof = 0;
  const std::vector<std::size_t> order = seeded_permutation(groups.size(), seed);
  out.raw.reserve(groups.size());
  out.applied.reserve(groups.size());
  out.samples_per_point.reserve(groups.size());
  for (std::size_t idx : order) {
    const Group& g = groups[idx];
    const int k = static_cast<int>(g.members.size());
    const Vec3 mean = g.sum / k;
    out.raw.push_back(mean / field_ut);
    out.samples_per_point.push_back(k);
    // A point's applied field is known only if every one of its rows says so.
    if (g.applied_count == k) {
      out.applied.emplace_back(g.applied_sum / k / field_ut);
    } else {
      out.applied.emplace_back(std::nullopt);
    }
    if (k > 1) {
      for (const Vec3& m : g.members) scatter_sum += (m - mean).squaredNorm();
      scatter_dof += 3 * (k - 1);
    }
  }
  if (scatter_dof > 0) {
    out.repeat_noise_ut = std::sqrt(scatter_sum / scatter_dof);
    out.repeat_noise_dof = scatter_dof;
  }
  return out;
}

}  // namespace helmcal::calibration

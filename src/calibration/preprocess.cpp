#include "calibration/preprocess.hpp"

#include "calibration/stream_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

// 32 bytes: a recording without repeats has one per row, and their first touch (page faults)
// was most of prepare()'s time on 10^5 rows, so the applied sums and the members' layout live
// in arrays of their own, made only when some row has an applied field or some point repeats.
struct Group {
  Vec3 sum = Vec3::Zero();
  int applied_count = 0;
  int count = 0;
};

bool finite(const Vec3& v) { return v.allFinite(); }

}  // namespace

PreparedData prepare(const std::vector<Sample>& samples, double field_ut, std::uint64_t seed) {
  PreparedData out;
  std::vector<Group> groups;
  // Untouched capacity costs no page: a recording without repeats has a group per row, and
  // growing the vector row by row was 5 % of `helmcal calibrate` on 10^5 such rows (perf).
  groups.reserve(samples.size());
  const bool any_applied =
      std::any_of(samples.begin(), samples.end(), [](const Sample& s) { return s.applied_ut.has_value(); });
  std::vector<Vec3> applied_sum;  // per group, when any_applied
  if (any_applied) applied_sum.reserve(samples.size());
  // Point ids to groups: a table indexed by id when the ids are dense (a campaign's 0..n-1, a
  // recording's row numbers), else a hash map. 10^5 distinct ids through the hash map were about
  // 15 % of `helmcal calibrate` on 10^5 one-sample points (perf). Same groups either way.
  long min_id = std::numeric_limits<long>::max(), max_id = -1;
  for (const Sample& s : samples)
    if (s.point >= 0) {
      min_id = std::min(min_id, s.point);
      max_id = std::max(max_id, s.point);
    }
  constexpr std::uint32_t kNoGroup = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> group_of_id;
  if (max_id >= 0 && static_cast<std::size_t>(max_id - min_id) < 4 * samples.size() + 1024 &&
      samples.size() < kNoGroup)
    group_of_id.assign(static_cast<std::size_t>(max_id - min_id) + 1, kNoGroup);
  std::unordered_map<long, std::size_t> index_of_point;
  // The used readings and their group, for the within-point scatter: one array for all groups
  // rather than a vector per point (1e5 small allocations cost more than the fit, profiled).
  struct Used {
    std::size_t sample;
    std::size_t group;
  };
  std::vector<Used> used;
  used.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (s.overflow) {
      ++out.rejected_overflow;
      continue;
    }
    if (!finite(s.reading_ut) || (s.applied_ut && !finite(*s.applied_ut))) {
      ++out.rejected_non_finite;
      continue;
    }
    ++out.rows_used;
    // A new group: its applied sum beside it when there are applied fields at all.
    const auto new_group = [&] {
      groups.emplace_back();
      if (any_applied) applied_sum.emplace_back(Vec3::Zero());
      return groups.size() - 1;
    };
    std::size_t g;
    if (s.point < 0) {
      g = new_group();
    } else if (!group_of_id.empty()) {
      std::uint32_t& slot = group_of_id[static_cast<std::size_t>(s.point - min_id)];
      if (slot == kNoGroup) slot = static_cast<std::uint32_t>(new_group());
      g = slot;
    } else {
      auto [it, inserted] = index_of_point.try_emplace(s.point, groups.size());
      if (inserted) new_group();
      g = it->second;
    }
    Group& group = groups[g];
    group.sum += s.reading_ut;
    ++group.count;
    used.push_back({i, g});
    if (s.applied_ut) {
      applied_sum[g] += *s.applied_ut;
      ++group.applied_count;
    }
  }

  // The members are read only for points with repeats: a recording of one sample per point
  // needs none of them (3 MB and their page faults on 10^5 rows).
  const bool any_repeats = groups.size() < used.size();
  std::vector<std::size_t> first_member;  // into members, laid out group by group
  std::vector<Vec3> members;
  if (any_repeats) {
    first_member.resize(groups.size());
    std::size_t next_member = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      first_member[g] = next_member;
      next_member += static_cast<std::size_t>(groups[g].count);
    }
    members.resize(next_member);
    std::vector<std::size_t> filled(groups.size(), 0);
    for (const Used& u : used) members[first_member[u.group] + filled[u.group]++] = samples[u.sample].reading_ut;
  }

  double scatter_sum = 0.0;
  int scatter_dof = 0;
  const std::vector<std::size_t> order = seeded_permutation(groups.size(), seed);
  out.raw.reserve(groups.size());
  out.applied.reserve(groups.size());
  out.samples_per_point.reserve(groups.size());
  for (std::size_t idx : order) {
    const Group& g = groups[idx];
    const int k = g.count;
    const Vec3 mean = g.sum / k;
    out.raw.push_back(mean / field_ut);
    out.samples_per_point.push_back(k);
    // A point's applied field is known only if every one of its rows says so.
    if (g.applied_count == k) {
      out.applied.emplace_back(applied_sum[idx] / k / field_ut);
    } else {
      out.applied.emplace_back(std::nullopt);
    }
    if (k > 1) {
      for (int m = 0; m < k; ++m) scatter_sum += (members[first_member[idx] + static_cast<std::size_t>(m)] - mean).squaredNorm();
      scatter_dof += 3 * (k - 1);
    }
  }
  if (scatter_dof > 0) {
    out.repeat_noise_ut = std::sqrt(scatter_sum / scatter_dof);
    out.repeat_noise_dof = scatter_dof;
  }
  // Only when the repeats cannot give the noise (noise_choice.hpp's rule): the stream's
  // estimate needs the rows in recorded order, and costs a few medians over them.
  if (scatter_dof < kMinRepeatNoiseDof) {
    std::vector<Vec3> readings;
    readings.reserve(used.size());
    for (const Used& u : used) readings.push_back(samples[u.sample].reading_ut);
    out.stream_noise_ut = stream_noise_ut(readings, field_ut);
  }
  return out;
}

}  // namespace helmcal::calibration

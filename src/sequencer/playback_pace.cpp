#include "sequencer/playback_pace.hpp"

#include <Eigen/LU>

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "common/error.hpp"
#include "sequencer/supply_model.hpp"

namespace helmcal::sequencer {

PlaybackPlan playback_plan(const playback::Profile& profile, int loop, double speed, const Mat3& k_ut_per_a,
                           const Mat3& fixture_to_coil, const Vec3& earth_field_ut) {
  PlaybackPlan plan;
  plan.profile = profile;
  plan.speed = speed;
  const std::size_t per_loop = profile.samples.size();
  if (per_loop == 0 || !(speed > 0) || loop < 1) return plan;
  // As step_playback.cpp: a loop restarts one (last) interval after the profile's end.
  const double last_interval_s =
      per_loop > 1 ? profile.samples[per_loop - 1].t_s - profile.samples[per_loop - 2].t_s : 1.0;
  const double loop_period_s = profile.duration_s() + last_interval_s;
  const Mat3 k_inv = k_ut_per_a.inverse();
  for (int l = 0; l < loop; ++l) {
    for (std::size_t i = 0; i < per_loop; ++i) {
      const playback::ProfileSample& s = profile.samples[i];
      plan.wall_t_s.push_back((l * loop_period_s + s.t_s) / speed);
      plan.current_a.push_back(k_inv * (fixture_to_coil * s.field_ut - earth_field_ut));
      plan.sample.push_back(i);
    }
  }
  return plan;
}

PlaybackPace pace_playback(const PlaybackPlan& plan, const SupplyFigures& supply, double reference_rate_hz) {
  PlaybackPace pace;
  SupplyModel model(supply);
  // The engine takes the reference's first reading whose line began after the change
  // (Magnetometer::read_after): on average half a period (campaign_estimate.cpp, sampling_s). The
  // sensor's reading is taken from the same moment and waits in its buffer meanwhile.
  const double reference_s = reference_rate_hz > 0 ? 0.5 / reference_rate_hz : 0.0;
  const std::size_t n = plan.wall_t_s.size();
  pace.updates = static_cast<long>(n);
  pace.holdable_speed = std::numeric_limits<double>::infinity();
  for (std::size_t u = 0; u < n; ++u) {
    model.wait_until(plan.wall_t_s[u]);
    const double start_s = model.now_s();
    const std::vector<long> before = model.requests();
    const long flips_before = model.flips();
    model.set_currents(plan.current_a[u]);
    model.read_currents();
    model.wait(reference_s);
    const double needed_s = model.now_s() - start_s;
    if (u == 0) continue;  // the first ramps from zero before the schedule matters
    // Each update must be done by the next; the last one by the time a loop would restart (one
    // last interval later, as step_playback.cpp schedules it).
    const double interval_s = u + 1 < n ? plan.wall_t_s[u + 1] - plan.wall_t_s[u] : plan.wall_t_s[u] - plan.wall_t_s[u - 1];
    const double ratio = interval_s > 0 ? needed_s / interval_s : std::numeric_limits<double>::infinity();
    if (ratio > pace.worst_ratio) {
      pace.worst_ratio = ratio;
      pace.worst_needed_s = needed_s;
      pace.worst_interval_s = interval_s;
      pace.worst_flips = model.flips() - flips_before;
      pace.worst_requests.assign(model.requests().size(), 0);
      for (std::size_t l = 0; l < before.size(); ++l) pace.worst_requests[l] = model.requests()[l] - before[l];
      pace.worst_update = ratio > 1.0 ? static_cast<long>(u) : -1;
    }
  }
  pace.flips = model.flips();
  pace.seconds = n > 0 ? model.now_s() - plan.wall_t_s.front() : 0.0;
  if (pace.worst_ratio > 0) pace.holdable_speed = plan.speed / pace.worst_ratio;
  return pace;
}

PlaybackPace check_playback_pace(const PlaybackPlan& plan, const SupplyFigures& supply, double reference_rate_hz,
                                 const std::string& config_path) {
  const PlaybackPace pace = pace_playback(plan, supply, reference_rate_hz);
  if (pace.worst_update < 0) return pace;
  const std::size_t u = static_cast<std::size_t>(pace.worst_update);
  const std::size_t sample = plan.sample[u];
  // The link whose pace costs the update the most time names the key to raise.
  std::size_t busiest = 0;
  double busiest_s = -1;
  std::string requests_text;
  for (std::size_t l = 0; l < pace.worst_requests.size(); ++l) {
    const long count = pace.worst_requests[l];
    if (count == 0) continue;
    const double interval_s = l < supply.link_min_interval_s.size() ? supply.link_min_interval_s[l] : 0.0;
    const std::string key = supply.link_key(l);
    // "supply.links.x.max_requests_per_s" names the link "supply.links.x".
    const std::string link = key.substr(0, key.rfind('.'));
    requests_text += fmt::format("{}{} on {}{}", requests_text.empty() ? "" : ", ", count, link,
                                 interval_s > 0 ? fmt::format(" at {:g} per s", 1.0 / interval_s) : std::string(" (unpaced)"));
    if (count * interval_s > busiest_s) {
      busiest_s = count * interval_s;
      busiest = l;
    }
  }
  throw InputError(fmt::format(
      "{}: t_s = {} s: at speed {:g} this update comes {:.3g} s after the one before, but the lab needs {:.3g} s for "
      "it: {} Modbus requests ({}){}, then a reference reading (reference.rate_hz, {}); the lab keeps this profile "
      "up to speed {:.3g}: lower the speed to that (--speed, or the step's speed:), space the samples further apart, "
      "{}",
      plan.profile.where(sample), plan.profile.samples[sample].t_s, plan.speed, pace.worst_interval_s,
      pace.worst_needed_s, [&] {
        long total = 0;
        for (long c : pace.worst_requests) total += c;
        return total;
      }(),
      requests_text,
      pace.worst_flips > 0 ? fmt::format(" including {} polarity flip(s) where the current changes sign", pace.worst_flips)
                           : std::string(),
      config_path, pace.holdable_speed,
      busiest_s > 0 ? "or raise " + supply.link_key(busiest) + " if the unit answers faster"
                    : std::string("or poll the reference faster (its links are unpaced: its reading sets the pace)")));
}

}  // namespace helmcal::sequencer

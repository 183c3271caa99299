#include "sequencer/campaign_estimate.hpp"

#include <limits>
#include <set>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

#include <Eigen/LU>
#include <spdlog/fmt/fmt.h>

#include "calibration/sphere_points.hpp"
#include "hardware/orientation.hpp"
#include "sequencer/playback_pace.hpp"
#include "sequencer/supply_model.hpp"
#include "sequencer/sweep_order.hpp"

namespace helmcal::sequencer {

namespace {

double seconds(Millis d) { return std::chrono::duration<double>(d).count(); }

// The first sample taken is the first whose line began after the settle (Magnetometer::read_after):
// the stream's phase against the settle's end is arbitrary, so it comes on average half a period
// later, then one per period. (A flush cost one and a half: it cut the line on its way and the
// next one was waited for.)
double sampling_s(int samples, double rate_hz) {
  return samples > 0 && rate_hz > 0 ? (samples - 0.5) / rate_hz : 0.0;
}

// The model's waits, each counted where the step's breakdown shows it.
struct StepClock {
  SupplyModel& supply;
  StepEstimate* e = nullptr;  // none: not broken down
  void settle(double s) {
    supply.wait(s);
    if (e) e->settle_s += s;
  }
  void sampling(double s) {
    supply.wait(s);
    if (e) e->sampling_s += s;
  }
  void other(double s) {
    supply.wait(s);
    if (e) e->other_s += s;
  }
};

void model_sweep(StepClock clock, const SweepStep& s, const CampaignFigures& f) {
  SupplyModel& supply = clock.supply;
  const std::vector<Vec3> directions = s.distribution == PointDistribution::equal_area
                                           ? calibration::equal_area_points(s.points)
                                           : calibration::uniform_random_points(s.points, s.seed);
  // The order the engine will walk, with E_hat unknown (zero) here.
  const std::vector<long> order =
      sweep_visit_order(s, directions, f.matrix_ut_per_a, Vec3::Zero(), relayed_channels(f.supply));
  // I = K^-1 (R b - E): the Earth field is not known yet, and moves every point by the same
  // current, so the steps between points (what the ramps cost) do not depend on it.
  const Mat3 k_inv = f.matrix_ut_per_a.inverse();
  const Mat3 r = hardware::rotation(s.orientation);
  for (const long p : order) {
    supply.set_currents(k_inv * (r * (s.field_ut * directions[static_cast<std::size_t>(p)])));
    clock.settle(seconds(s.settle));
    clock.sampling(sampling_s(s.samples, f.sensor_rate_hz));
    // The point's readback is the one that ended the change (CoilSupply::settled_currents): no request.
    clock.other(f.overhead_s_per_point);
  }
}

void model_earth_field(StepClock clock, const EarthFieldStep& s, const CampaignFigures& f) {
  SupplyModel& supply = clock.supply;
  for (int j = 0; j < 3; ++j) {
    for (int sign : {+1, -1}) {
      Vec3 current = Vec3::Zero();
      current(j) = sign * s.current_a;
      supply.set_currents(current);
      clock.settle(seconds(s.settle));
      clock.sampling(sampling_s(s.samples, f.reference_rate_hz));
    }
  }
  const Mat3 k_inv = f.matrix_ut_per_a.inverse();
  for (const Vec3& v : s.verify_ut) {
    supply.set_currents(k_inv * v);
    clock.settle(seconds(s.settle));
    clock.sampling(sampling_s(s.samples, f.reference_rate_hz));
  }
}

// The engine's playback (step_playback.cpp): coils off and the ambient field read, the updates
// on the profile's schedule (or later, where the supply cannot keep it), the ambient again. The
// Earth field is not known before the run: the currents are those of the profile alone, which
// is what the relays' flips follow (playback_pace.hpp).
void model_playback_step(StepClock clock, const PlaybackStep& s, const CampaignFigures& f) {
  SupplyModel& supply = clock.supply;
  const double ambient_s = sampling_s(s.ambient_samples, f.reference_rate_hz);
  supply.set_currents(Vec3::Zero());
  clock.sampling(ambient_s);
  const playback::Profile profile = playback::read_profile_csv(s.profile);
  const PlaybackPlan plan = playback_plan(profile, s.loop, s.speed, f.matrix_ut_per_a, hardware::rotation(s.orientation),
                                          Vec3::Zero());
  // The profile's own schedule (or the supply's pace where it is slower): the playback's time.
  clock.other(pace_playback(plan, f.supply, f.reference_rate_hz).seconds);
  supply.set_currents(Vec3::Zero());
  clock.sampling(ambient_s);
}

}  // namespace

CampaignEstimate estimate_campaign(const Procedure& procedure, const CampaignFigures& figures) {
  CampaignEstimate out;
  SupplyModel supply(figures.supply);
  for (const Step& step : procedure.steps) {
    StepEstimate e;
    e.kind = step.kind();
    e.location = step.location;
    e.name = e.kind;
    const double start = supply.now_s();
    const std::vector<long> requests_before = supply.requests();
    const std::array<long, kRequestKinds> kinds_before = supply.requests_by_kind();
    const long flips_before = supply.flips();
    StepClock clock{supply, &e};
    std::visit(
        [&](const auto& body) {
          using T = std::decay_t<decltype(body)>;
          if constexpr (std::is_same_v<T, SweepStep>) {
            model_sweep(clock, body, figures);
            e.points = body.points;
            e.name += std::string(" ") + std::string(hardware::to_string(body.orientation));
          } else if constexpr (std::is_same_v<T, EarthFieldStep>) {
            model_earth_field(clock, body, figures);
          } else if constexpr (std::is_same_v<T, CheckStep>) {
            supply.read_currents();
            clock.sampling(sampling_s(1, figures.sensor_rate_hz) + sampling_s(1, figures.reference_rate_hz));
          } else if constexpr (std::is_same_v<T, SelfTestStep>) {
            // Three bias states (positive, negative, off), each averaged.
            clock.sampling(3 * sampling_s(figures.self_test_samples, figures.sensor_rate_hz));
          } else if constexpr (std::is_same_v<T, ZeroStep>) {
            supply.set_currents(Vec3::Zero());
          } else if constexpr (std::is_same_v<T, WaitStep>) {
            clock.other(seconds(body.duration));
          } else if constexpr (std::is_same_v<T, PlaybackStep>) {
            model_playback_step(clock, body, figures);
          } else if constexpr (std::is_same_v<T, PromptStep>) {
            ++out.prompts;  // the outputs go off for the operator: the next change activates again
            supply.deactivate();
          }
          // combine and calibrate are computation: milliseconds.
        },
        step.body);
    e.seconds = supply.now_s() - start;
    e.requests = supply.requests();
    for (std::size_t l = 0; l < e.requests.size(); ++l) e.requests[l] -= requests_before[l];
    e.requests_by_kind = supply.requests_by_kind();
    for (std::size_t k = 0; k < kRequestKinds; ++k) e.requests_by_kind[k] -= kinds_before[k];
    e.flips = supply.flips() - flips_before;
    out.total_s += e.seconds;
    out.steps.push_back(e);
  }
  return out;
}

double estimate_sweep_s(const SweepStep& sweep, const CampaignFigures& figures) {
  SupplyModel supply(figures.supply);
  model_sweep(StepClock{supply}, sweep, figures);
  return supply.now_s();
}

std::string duration_text(double s) {
  if (!(s >= 0)) return "unknown";
  if (s < 60) return fmt::format("{:.1f} s", s);
  const long total = std::lround(s);
  if (total < 3600) return fmt::format("{} min {:02d} s", total / 60, total % 60);
  return fmt::format("{} h {:02d} min", total / 3600, (total % 3600) / 60);
}

}  // namespace helmcal::sequencer

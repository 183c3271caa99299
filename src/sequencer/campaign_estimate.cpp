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
#include "sequencer/sweep_order.hpp"

namespace helmcal::sequencer {

namespace {

double seconds(Millis d) { return std::chrono::duration<double>(d).count(); }

// The driver's requests on a clock of the model's own: each link waits its interval after its
// previous request began (ModbusLink::pace), then takes one round trip.
class SupplyModel {
 public:
  explicit SupplyModel(const SupplyFigures& f) : f_(f), last_start_s_(f.link_min_interval_s.size(), -1e9) {}

  double now_s() const { return t_s_; }
  void wait(double s) { t_s_ += s; }

  void request(int link) {
    const std::size_t l = static_cast<std::size_t>(link) < last_start_s_.size() ? static_cast<std::size_t>(link) : 0;
    const double start = std::max(t_s_, last_start_s_[l] + f_.link_min_interval_s[l]);
    last_start_s_[l] = start;
    t_s_ = start + f_.request_s;
  }

  // CoilSupply::set_currents: faults; for a channel whose polarity relay must change, the ramp
  // to zero of it and of the channels sharing its output enable, the readback polled down, the
  // outputs off, the relay, the outputs on; the ramp, readback polled until within tolerance (for
  // supply.readback_settle_ms after the last write: the lab config's figure for the supply's own
  // slew and the coils' L/R), faults again.
  void set_currents(const Vec3& to_a) {
    read_status();
    std::set<int> flip;
    for (int i = 0; i < 3; ++i) {
      const std::size_t c = static_cast<std::size_t>(i);
      if (f_.polarity_link[c] >= 0 && to_a(i) != 0 && (to_a(i) > 0 ? 1 : -1) != sign_[c]) flip.insert(i);
    }
    if (!flip.empty()) {
      std::set<int> zeroed;
      for (int i = 0; i < 3; ++i)
        for (int f : flip)
          if (f_.enable_group[static_cast<std::size_t>(i)] == f_.enable_group[static_cast<std::size_t>(f)]) zeroed.insert(i);
      Vec3 mid = to_a;
      for (int i : zeroed) mid(i) = 0;
      settle(zeroed, ramp(mid));
      switch_outputs(zeroed);
      for (int i : flip) {
        request(f_.polarity_link[static_cast<std::size_t>(i)]);
        sign_[static_cast<std::size_t>(i)] = to_a(i) > 0 ? 1 : -1;
      }
      switch_outputs(zeroed);
    }
    settle({0, 1, 2}, ramp(to_a));
    read_status();
  }

  void read_currents() { read_currents({0, 1, 2}); }

 private:
  void read_currents(const std::set<int>& channels) {
    for (int i : channels) request(f_.channel_link[static_cast<std::size_t>(i)]);
  }

  void settle(const std::set<int>& channels, bool moved) {
    const double last_write_s = t_s_;
    read_currents(channels);
    while (moved && t_s_ - last_write_s < f_.readback_settle_s) {
      wait(f_.poll_interval_s);
      read_currents(channels);
    }
  }

  // One write per output enable among `channels` (off or on: the same cost).
  void switch_outputs(const std::set<int>& channels) {
    std::set<int> done;
    for (int i : channels) {
      const std::size_t c = static_cast<std::size_t>(i);
      if (done.insert(f_.enable_group[c]).second) request(f_.enable_link[c]);
    }
  }

  void read_status() {
    for (int link : f_.status_links) request(link);
  }

  // The same stepping as the driver's ramp(): each step goes as far as the elapsed time allows.
  bool ramp(const Vec3& to_a) {
    const Vec3 from = setpoint_a_;
    const double span_a = (to_a - from).cwiseAbs().maxCoeff();
    if (span_a == 0) return false;
    const double step_s = f_.ramp_step_s;
    const int steps = std::max(1, static_cast<int>(std::ceil(span_a / (f_.max_slew_a_per_s * step_s) - 1e-9)));
    const double start = t_s_;
    int k = 0;
    while (k < steps) {
      k = std::clamp(static_cast<int>(std::floor((t_s_ - start) / step_s + 1e-9)) + 1, k + 1, steps);
      const Vec3 s = k == steps ? to_a : Vec3(from + (to_a - from) * (static_cast<double>(k) / steps));
      for (int i = 0; i < 3; ++i) {
        if (s(i) != setpoint_a_(i)) {
          request(f_.channel_link[static_cast<std::size_t>(i)]);
          setpoint_a_(i) = s(i);
        }
      }
      if (k < steps) wait(step_s);
    }
    return true;
  }

  const SupplyFigures& f_;
  std::vector<double> last_start_s_;
  double t_s_ = 0;
  Vec3 setpoint_a_ = Vec3::Zero();
  std::array<int, 3> sign_{1, 1, 1};  // each polarity relay's direction; at rest after activation
};

// The first sample taken is the first whose line began after the settle (Magnetometer::read_after):
// the stream's phase against the settle's end is arbitrary, so it comes on average half a period
// later, then one per period. (A flush cost one and a half: it cut the line on its way and the
// next one was waited for.)
double sampling_s(int samples, double rate_hz) {
  return samples > 0 && rate_hz > 0 ? (samples - 0.5) / rate_hz : 0.0;
}

void model_sweep(SupplyModel& supply, const SweepStep& s, const CampaignFigures& f) {
  const std::vector<Vec3> directions = s.distribution == PointDistribution::equal_area
                                           ? calibration::equal_area_points(s.points)
                                           : calibration::uniform_random_points(s.points, s.seed);
  std::vector<long> order;
  if (s.nearest_neighbour_order) {
    order = nearest_neighbour_order(directions);
  } else {
    for (long p = 0; p < s.points; ++p) order.push_back(p);
  }
  // I = K^-1 (R b - E): the Earth field is not known yet, and moves every point by the same
  // current, so the steps between points (what the ramps cost) do not depend on it.
  const Mat3 k_inv = f.matrix_ut_per_a.inverse();
  const Mat3 r = hardware::rotation(s.orientation);
  for (const long p : order) {
    supply.set_currents(k_inv * (r * (s.field_ut * directions[static_cast<std::size_t>(p)])));
    supply.wait(seconds(s.settle) + sampling_s(s.samples, f.sensor_rate_hz));
    supply.read_currents();
    supply.wait(f.overhead_s_per_point);
  }
}

void model_earth_field(SupplyModel& supply, const EarthFieldStep& s, const CampaignFigures& f) {
  for (int j = 0; j < 3; ++j) {
    for (int sign : {+1, -1}) {
      Vec3 current = Vec3::Zero();
      current(j) = sign * s.current_a;
      supply.set_currents(current);
      supply.wait(seconds(s.settle) + sampling_s(s.samples, f.reference_rate_hz));
    }
  }
  const Mat3 k_inv = f.matrix_ut_per_a.inverse();
  for (const Vec3& v : s.verify_ut) {
    supply.set_currents(k_inv * v);
    supply.wait(seconds(s.settle) + sampling_s(s.samples, f.reference_rate_hz));
  }
}

}  // namespace

CampaignEstimate estimate_campaign(const Procedure& procedure, const CampaignFigures& figures) {
  CampaignEstimate out;
  SupplyModel supply(figures.supply);
  for (const Step& step : procedure.steps) {
    StepEstimate e{step.kind(), step.location, 0, 0};
    const double start = supply.now_s();
    std::visit(
        [&](const auto& body) {
          using T = std::decay_t<decltype(body)>;
          if constexpr (std::is_same_v<T, SweepStep>) {
            model_sweep(supply, body, figures);
            e.points = body.points;
          } else if constexpr (std::is_same_v<T, EarthFieldStep>) {
            model_earth_field(supply, body, figures);
          } else if constexpr (std::is_same_v<T, CheckStep>) {
            supply.read_currents();
            supply.wait(sampling_s(1, figures.sensor_rate_hz) + sampling_s(1, figures.reference_rate_hz));
          } else if constexpr (std::is_same_v<T, SelfTestStep>) {
            // Three bias states (positive, negative, off), each averaged.
            supply.wait(3 * sampling_s(figures.self_test_samples, figures.sensor_rate_hz));
          } else if constexpr (std::is_same_v<T, ZeroStep>) {
            supply.set_currents(Vec3::Zero());
          } else if constexpr (std::is_same_v<T, WaitStep>) {
            supply.wait(seconds(body.duration));
          } else if constexpr (std::is_same_v<T, PromptStep>) {
            ++out.prompts;  // the outputs go off for the operator: the next change ramps from zero
            supply.set_currents(Vec3::Zero());
          }
          // combine and calibrate are computation: milliseconds.
        },
        step.body);
    e.seconds = supply.now_s() - start;
    out.total_s += e.seconds;
    out.steps.push_back(e);
  }
  return out;
}

double estimate_sweep_s(const SweepStep& sweep, const CampaignFigures& figures) {
  SupplyModel supply(figures.supply);
  model_sweep(supply, sweep, figures);
  return supply.now_s();
}

std::string duration_text(double s) {
  if (!(s >= 0)) return "unknown";
  if (s < 60) return fmt::format("{:.1f} s", s);
  const long total = std::lround(s);
  if (total < 3600) return fmt::format("{} min {:02d} s", total / 60, total % 60);
  return fmt::format("{} h {:02d} min", total / 3600, (total % 3600) / 60);
}

UpdateBudget update_budget(const SupplyFigures& supply) {
  UpdateBudget tightest;
  double least_updates_per_s = std::numeric_limits<double>::infinity();
  for (std::size_t link = 0; link < supply.link_min_interval_s.size(); ++link) {
    const double interval_s = supply.link_min_interval_s[link];
    if (interval_s <= 0) continue;  // unlimited
    int requests = 0;
    for (int channel_link : supply.channel_link) requests += channel_link == static_cast<int>(link) ? 2 : 0;
    if (requests == 0) continue;
    const double rate = 1.0 / interval_s;
    if (rate / requests < least_updates_per_s) {
      least_updates_per_s = rate / requests;
      tightest = {rate, requests};
    }
  }
  return tightest;
}

}  // namespace helmcal::sequencer

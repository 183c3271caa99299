// The filter of `ambient: cancel` (docs/ambient.md): a first-order low-pass in time over the
// monitor's d. Its step response, its lag forgetting an old value over a gap, its noise, and the
// policy's cancel mode read with its filter and a flagged point judged against the d cancelled.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.hpp"
#include "sequencer/ambient_filter.hpp"
#include "sequencer/ambient_watch.hpp"

namespace helmcal::sequencer {
namespace ambient_filter_test {

TEST(AmbientFilter, TheFirstSampleIsTheValueAndAStepIsFollowedAsOneMinusExpOfTimeOverTau) {
  AmbientFilter f(0.02);
  EXPECT_TRUE(f.empty());
  EXPECT_EQ(f.value_ut(), Vec3::Zero());
  f.add(Vec3(0.1, 0.0, 0.0), 100.0);
  EXPECT_FALSE(f.empty());
  EXPECT_EQ(f.value_ut(), Vec3(0.1, 0.0, 0.0));
  // A 0.45 uT step, sampled at 100 Hz: after t it has come 1 - exp(-t / tau) of the way.
  const Vec3 step(0.0, 0.27, 0.36);
  for (int k = 1; k <= 4; ++k) {
    f.add(Vec3(0.1, 0.0, 0.0) + step, 100.0 + 0.01 * k);
    const double left = std::exp(-0.01 * k / 0.02);
    EXPECT_NEAR((f.value_ut() - Vec3(0.1, 0.0, 0.0) - step).norm(), 0.45 * left, 1e-12) << k;
  }
}

TEST(AmbientFilter, AGapLongAgainstTauForgetsTheOldValueAndTimeNeverRunsBack) {
  AmbientFilter f(0.02);
  f.add(Vec3::Zero(), 10.0);
  f.add(Vec3(0.0, 0.0, 0.45), 10.2);  // ten time constants later (a point's ramp and settle)
  EXPECT_NEAR(f.value_ut()(2), 0.45, 0.45 * 5e-5);
  AmbientFilter g(0.02);
  g.add(Vec3::Zero(), 10.0);
  g.add(Vec3(0.0, 0.0, 1.0), 9.9);  // out of order: simultaneous, it moves nothing
  EXPECT_EQ(g.value_ut(), Vec3::Zero());
  AmbientFilter latest(0.0);
  latest.add(Vec3::Zero(), 1.0);
  latest.add(Vec3(1.0, 2.0, 3.0), 1.0);
  EXPECT_EQ(latest.value_ut(), Vec3(1.0, 2.0, 3.0));
}

TEST(AmbientFilter, ItsNoiseIsTheMonitorsTimesTheSquareRootOfDtOverTwoTauLessIt) {
  // Steady state of y += a (x - y) with white x: var(y) = var(x) a / (2 - a), a = 1 - exp(-dt/tau).
  const double dt_s = 0.02, tau_s = 0.1, sigma_ut = 0.001;
  const double a = 1.0 - std::exp(-dt_s / tau_s);
  AmbientFilter f(tau_s);
  std::mt19937 gen(7);
  std::normal_distribution<double> noise(0.0, sigma_ut);
  double sum_sq = 0;
  long n = 0;
  for (int k = 0; k < 200000; ++k) {
    f.add(Vec3(noise(gen), 0.0, 0.0), k * dt_s);
    if (k > 100) {
      sum_sq += f.value_ut()(0) * f.value_ut()(0);
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sum_sq / n), sigma_ut * std::sqrt(a / (2.0 - a)), 0.03 * sigma_ut * std::sqrt(a / (2.0 - a)));
}

std::string policy_error_of(const std::string& text) {
  try {
    (void)parse_ambient_policy("p.yaml", YAML::Load(text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(AmbientCancel, TheModeReadsWithItsFilterAndAPointIsJudgedAgainstTheDCancelled) {
  EXPECT_EQ(parse_ambient_policy("p.yaml", YAML::Load("cancel")).mode, AmbientPolicy::Mode::cancel);
  const AmbientPolicy p = parse_ambient_policy("p.yaml", YAML::Load("{mode: cancel, filter_s: 0.05}"));
  EXPECT_DOUBLE_EQ(p.filter_s, 0.05);
  EXPECT_DOUBLE_EQ(parse_ambient_policy("p.yaml", YAML::Load("cancel")).filter_s, AmbientPolicy{}.filter_s);
  EXPECT_NE(policy_error_of("{mode: watch, filter_s: 0.05}").find("p.yaml:1:25: ambient.filter_s is the filter of mode: cancel"),
            std::string::npos)
      << policy_error_of("{mode: watch, filter_s: 0.05}");
  EXPECT_NE(policy_error_of("{mode: cancel, filter_s: 0}").find("p.yaml:1:26"), std::string::npos);

  const Vec3 step(0.0, 0.27, 0.36);
  EXPECT_FALSE(ambient_flagged({"initial", 1, step, 0.0, step}, 0.3));              // the step, cancelled
  EXPECT_TRUE(ambient_flagged({"initial", 2, step, 0.0, Vec3::Zero()}, 0.3));       // the step, not cancelled
  EXPECT_TRUE(ambient_flagged({"initial", 3, Vec3::Zero(), 0.0, step}, 0.3));       // cancelled after it ended
  EXPECT_TRUE(ambient_flagged({"initial", 4, step, 0.45, step}, 0.3));              // an edge within the point
  const AmbientSummary s = summarize_ambient({{"initial", 1, step, 0.0, step}, {"initial", 2, step, 0.0, Vec3::Zero()}}, 0.3);
  EXPECT_EQ(s.flagged, 1);
  EXPECT_NEAR(s.largest_change_ut, 0.45, 1e-12);
  EXPECT_NE(ambient_reason(s, 0.3, true).find("at 1 of 2 points even with ambient: cancel"), std::string::npos);
}

}  // namespace ambient_filter_test
}  // namespace helmcal::sequencer

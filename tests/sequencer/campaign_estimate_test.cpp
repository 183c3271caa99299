// The campaign-time estimator: each lab figure moves the prediction the way the driver's loop
// would, and the paced ramp costs what its requests cost.
#include <gtest/gtest.h>

#include "sequencer/campaign_estimate.hpp"

namespace helmcal::sequencer {
namespace {

Procedure one_sweep(int points, int samples, int settle_ms) {
  return parse_procedure("metadata: {name: t}\nsteps:\n  - check\n  - earth_field: {settle_s: 0}\n"
                         "  - prompt: {message: turn}\n  - sweep: {points: " + std::to_string(points) +
                             ", samples: " + std::to_string(samples) + ", settle_s: " +
                             std::to_string(settle_ms / 1000.0) + "}\n",
                         "t.yaml");
}

SweepStep sweep(int points, int samples, int settle_ms) {
  SweepStep s;
  s.points = points;
  s.samples = samples;
  s.settle = Millis(settle_ms);
  return s;
}

TEST(CampaignEstimate, SettleAndSamplesAddTheirTimePerPoint) {
  CampaignFigures f;
  const double base = estimate_sweep_s(sweep(50, 1, 0), f);
  EXPECT_NEAR(estimate_sweep_s(sweep(50, 1, 100), f) - base, 50 * 0.1, 1e-6);
  EXPECT_NEAR(estimate_sweep_s(sweep(50, 5, 0), f) - base, 50 * 4 / f.sensor_rate_hz, 1e-6);
}

// A point's first sample is the first whose line began after the settle (nothing is flushed):
// half a period on average, where a flush cost one and a half.
TEST(CampaignEstimate, TheFirstSampleOfAPointCostsHalfAPeriod) {
  CampaignFigures f;
  CampaignFigures instant = f;
  instant.sensor_rate_hz = 1e9;
  const double one_sample_s = estimate_sweep_s(sweep(50, 1, 0), f) - estimate_sweep_s(sweep(50, 1, 0), instant);
  EXPECT_NEAR(one_sample_s, 50 * 0.5 / f.sensor_rate_hz, 1e-6);
}

TEST(CampaignEstimate, RampTimeFollowsTheSlewLimit) {
  CampaignFigures f;
  f.overhead_s_per_point = 0;
  f.supply.max_slew_a_per_s = 2.0;
  const double slow = estimate_sweep_s(sweep(40, 1, 0), f);
  f.supply.max_slew_a_per_s = 20.0;
  const double fast = estimate_sweep_s(sweep(40, 1, 0), f);
  EXPECT_GT(slow, 3 * fast);
  // A 60 uT sphere at 40 uT/A spans 3 A; the nearest-neighbour walk is a fraction of that per
  // point, so at 2 A/s each point's ramp takes a sizeable fraction of a second.
  EXPECT_GT(slow / 40, 0.1);
}

TEST(CampaignEstimate, APacedLinkCostsItsIntervalPerRequest) {
  CampaignFigures f;
  const double unpaced = estimate_sweep_s(sweep(20, 1, 0), f);
  f.supply.link_min_interval_s = {1.0 / 8};
  const double paced = estimate_sweep_s(sweep(20, 1, 0), f);
  // Per point at least the three readbacks after the ramp and the three after sampling, 1/8 s each.
  EXPECT_GT(paced - unpaced, 20 * 6 / 8.0 * 0.9);
  // Three links at 8 requests/s each go three times as fast as one link at 8/s for the same
  // requests (each channel has its own budget).
  f.supply.link_min_interval_s = {1.0 / 8, 1.0 / 8, 1.0 / 8};
  f.supply.channel_link = {0, 1, 2};
  const double per_axis = estimate_sweep_s(sweep(20, 1, 0), f);
  EXPECT_LT(per_axis, paced * 0.6);
}

TEST(CampaignEstimate, StatusRegistersAreReadBeforeAndAfterEachChange) {
  CampaignFigures f;
  f.supply.link_min_interval_s = {0.1};
  const double none = estimate_sweep_s(sweep(10, 1, 0), f);
  f.supply.status_links = {0};
  const double one = estimate_sweep_s(sweep(10, 1, 0), f);
  EXPECT_NEAR(one - none, 10 * 2 * 0.1, 0.1 * 10 * 0.5);
}

TEST(CampaignEstimate, TheReadbackIsPolledForItsSettleTime) {
  CampaignFigures f;
  const double at_once = estimate_sweep_s(sweep(10, 1, 0), f);
  f.supply.readback_settle_s = 0.025;
  const double polled = estimate_sweep_s(sweep(10, 1, 0), f);
  // Three polls of 10 ms reach 25 ms after the last write.
  EXPECT_NEAR(polled - at_once, 10 * 0.030, 10 * 0.005);
}

TEST(CampaignEstimate, PromptsAreExcludedAndStepsAddUp) {
  CampaignFigures f;
  const CampaignEstimate e = estimate_campaign(one_sweep(30, 2, 50), f);
  ASSERT_EQ(e.steps.size(), 4u);
  EXPECT_EQ(e.prompts, 1);
  double sum = 0;
  for (const auto& s : e.steps) sum += s.seconds;
  EXPECT_NEAR(sum, e.total_s, 1e-9);
  EXPECT_EQ(e.steps[3].kind, "sweep");
  EXPECT_EQ(e.steps[3].points, 30);
  EXPECT_GT(e.steps[3].seconds, 30 * (0.05 + 1.5 / f.sensor_rate_hz));
  EXPECT_GT(e.steps[1].seconds, 0.0);  // earth_field: six reversals and the verification
}

// `validate --explain`: a sweep's time splits into the settle, the samples, the sequencer's own
// cost and the supply's (the rest), and its requests are counted per link and per purpose.
TEST(CampaignEstimate, ASweepsTimeSplitsIntoSettleSamplingAndTheSupplysShare) {
  CampaignFigures f;
  f.supply.link_min_interval_s = {1.0 / 8};
  f.supply.status_links = {0};
  const CampaignEstimate e = estimate_campaign(one_sweep(30, 2, 50), f);
  const StepEstimate& sweep = e.steps[3];
  EXPECT_NEAR(sweep.settle_s, 30 * 0.05, 1e-9);
  EXPECT_NEAR(sweep.sampling_s, 30 * 1.5 / f.sensor_rate_hz, 1e-9);
  EXPECT_NEAR(sweep.other_s, 30 * f.overhead_s_per_point, 1e-9);
  // The supply's share is what the paced link costs: every request waits 1/8 s after the last.
  long requests = 0;
  for (long n : sweep.requests) requests += n;
  EXPECT_EQ(sweep.requests.size(), 1u);
  EXPECT_GE(sweep.seconds, (requests - 1) / 8.0);
  EXPECT_GT(sweep.supply_s(), 0.0);
  // Per point: the status read before and after the change, a readback of each channel after the
  // ramp and after the samples; no relays on this lab.
  const auto kind = [&](RequestKind k) { return sweep.requests_by_kind[static_cast<std::size_t>(k)]; };
  EXPECT_EQ(kind(RequestKind::status), 30 * 2);
  EXPECT_EQ(kind(RequestKind::readback), 30 * 6);
  EXPECT_GE(kind(RequestKind::setpoint), 30);
  EXPECT_EQ(kind(RequestKind::relay), 0);
  EXPECT_EQ(sweep.flips, 0);
  long by_kind = 0;
  for (long n : sweep.requests_by_kind) by_kind += n;
  EXPECT_EQ(by_kind, requests);
}

// On a lab of unipolar channels behind polarity relays, each reversal is a relay request, counted
// with the flips, and switches the output enable off and on.
TEST(CampaignEstimate, RelayFlipsAreCountedWithTheirRequests) {
  CampaignFigures f;
  f.supply.link_min_interval_s = {0.0, 0.0};
  f.supply.polarity_link = {1, 1, 1};
  const CampaignEstimate e = estimate_campaign(one_sweep(40, 1, 0), f);
  const StepEstimate& sweep = e.steps[3];
  // Directions over the whole sphere reverse every channel somewhere.
  EXPECT_GE(sweep.flips, 3);
  EXPECT_EQ(sweep.requests_by_kind[static_cast<std::size_t>(RequestKind::relay)], sweep.flips);
  EXPECT_EQ(sweep.requests.at(1), sweep.flips);  // the relay board's link carries only the relays
  EXPECT_GE(sweep.requests_by_kind[static_cast<std::size_t>(RequestKind::enable)], 2);
}

TEST(CampaignEstimate, DurationText) {
  EXPECT_EQ(duration_text(14.24), "14.2 s");
  EXPECT_EQ(duration_text(185), "3 min 05 s");
  EXPECT_EQ(duration_text(3720), "1 h 02 min");
}

}  // namespace
}  // namespace helmcal::sequencer

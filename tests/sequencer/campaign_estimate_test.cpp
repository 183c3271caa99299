// The campaign-time estimator: each lab figure moves the prediction the way the driver's loop
// would, and the paced ramp costs what its requests cost.
#include <gtest/gtest.h>

#include "sequencer/campaign_estimate.hpp"
#include "sequencer/supply_model.hpp"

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
  // Per point at least the three readbacks after the ramp, 1/8 s each (the point's readback is
  // the one that ended the change: none after sampling).
  EXPECT_GT(paced - unpaced, 20 * 3 / 8.0 * 0.9);
  // Three links at 8 requests/s each go three times as fast as one link at 8/s for the same
  // requests (each channel has its own budget).
  f.supply.link_min_interval_s = {1.0 / 8, 1.0 / 8, 1.0 / 8};
  f.supply.channel_link = {0, 1, 2};
  const double per_axis = estimate_sweep_s(sweep(20, 1, 0), f);
  EXPECT_LT(per_axis, paced * 0.6);
}

// A status register no readback block holds is read once per change, after it.
TEST(CampaignEstimate, AStatusReadOnItsOwnIsReadAfterEachChange) {
  CampaignFigures f;
  f.supply.link_min_interval_s = {0.1};
  const double none = estimate_sweep_s(sweep(10, 1, 0), f);
  f.supply.status_links = {0};
  const double one = estimate_sweep_s(sweep(10, 1, 0), f);
  EXPECT_NEAR(one - none, 10 * 1 * 0.1, 0.1 * 10 * 0.5);
}

// Three Riden units, each on its own link at 8 requests/s, each readback and status in one block:
// a change is one setpoint write and one read per link, the three links at once, and a move
// larger than one ramp_step at the slew limit (0.4 A) but within one link interval (2.5 A) is one
// write.
TEST(CampaignEstimate, ThreeLinksGoAtOnceAndABlockReadCarriesTheStatus) {
  SupplyFigures s;
  s.max_slew_a_per_s = 20.0;
  s.ramp_step_s = 0.020;
  s.link_min_interval_s = {0.125, 0.125, 0.125};
  s.channel_link = {0, 1, 2};
  s.enable_link = {0, 1, 2};
  for (int i = 0; i < 3; ++i) {
    SupplyFigures::ReadBlock b;
    b.link = i;
    b.channels[static_cast<std::size_t>(i)] = true;
    b.statuses = 1;
    s.readback_blocks.push_back(b);
  }
  SupplyModel m(s);
  m.activate();
  m.wait(1.0);  // the links idle: no request waits for the one before
  const std::vector<long> before = m.requests();
  const auto kinds_before = m.requests_by_kind();
  const double start_s = m.now_s();
  m.set_currents({1.0, 0.7, 1.0});
  for (std::size_t l = 0; l < 3; ++l) EXPECT_EQ(m.requests()[l] - before[l], 2) << "link " << l;
  const auto kind = [&](RequestKind k) {
    const auto i = static_cast<std::size_t>(k);
    return m.requests_by_kind()[i] - kinds_before[i];
  };
  EXPECT_EQ(kind(RequestKind::setpoint), 3);
  EXPECT_EQ(kind(RequestKind::readback), 3);
  EXPECT_EQ(kind(RequestKind::status), 0) << "read with the readback";
  // The writes at once, then each link's read one interval later: one link's time, not three.
  EXPECT_NEAR(m.now_s() - start_s, 0.125 + s.request_s, 1e-9);
  // The same status read on its own costs one request per link after the change.
  for (auto& b : s.readback_blocks) b.statuses = 0;
  s.status_links = {0, 1, 2};
  SupplyModel separate(s);
  separate.activate();
  separate.wait(1.0);
  const std::vector<long> separate_before = separate.requests();
  separate.set_currents({1.0, 0.7, 1.0});
  for (std::size_t l = 0; l < 3; ++l) EXPECT_EQ(separate.requests()[l] - separate_before[l], 3) << "link " << l;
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
  // Per point: the status read after the change and a readback of each channel after the ramp
  // (the point's readback is that one); no relays on this lab. The outputs going on after the
  // prompt (activation) read the status twice and every readback twice.
  const auto kind = [&](RequestKind k) { return sweep.requests_by_kind[static_cast<std::size_t>(k)]; };
  EXPECT_EQ(kind(RequestKind::status), 30 * 1 + 2);
  EXPECT_EQ(kind(RequestKind::readback), 30 * 3 + 2 * 3);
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
  // Each flip is one relay request; the outputs going on after the prompt (activation) reset the
  // three relays to normal first.
  EXPECT_EQ(sweep.requests_by_kind[static_cast<std::size_t>(RequestKind::relay)], sweep.flips + 3);
  EXPECT_EQ(sweep.requests.at(1), sweep.flips + 3);  // the relay board's link carries only the relays
  EXPECT_GE(sweep.requests_by_kind[static_cast<std::size_t>(RequestKind::enable)], 2);
}

TEST(CampaignEstimate, DurationText) {
  EXPECT_EQ(duration_text(14.24), "14.2 s");
  EXPECT_EQ(duration_text(185), "3 min 05 s");
  EXPECT_EQ(duration_text(3720), "1 h 02 min");
}

}  // namespace
}  // namespace helmcal::sequencer

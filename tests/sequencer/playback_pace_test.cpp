// Whether a lab keeps a playback's schedule: every request the driver makes per update on each
// link at its pace, each polarity flip, the reference's reading; and the campaign prediction
// counts the playback's own duration.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "common/error.hpp"
#include "sequencer/campaign_estimate.hpp"
#include "sequencer/playback_pace.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace {

// A Riden lab as the presets describe it: one unit per link (x, y, z) paced at 8 requests per
// second, each unit's status read on its own after a change, a relay board on a fourth link
// (unpaced) reversing each coil, each unit its own output enable.
SupplyFigures riden_lab() {
  SupplyFigures s;
  s.link_min_interval_s = {1.0 / 8, 1.0 / 8, 1.0 / 8, 0.0};
  s.link_keys = {"supply.links.x.max_requests_per_s", "supply.links.y.max_requests_per_s",
                 "supply.links.z.max_requests_per_s", "supply.links.relay.max_requests_per_s"};
  s.channel_link = {0, 1, 2};
  s.status_links = {0, 1, 2};
  s.polarity_link = {3, 3, 3};
  s.enable_link = {0, 1, 2};
  s.enable_group = {0, 1, 2};
  s.max_slew_a_per_s = 2.0;
  return s;
}

// bx on a 1 s grid, by and bz constant: n samples, bx_of(i) uT.
template <typename F>
playback::Profile profile(int n, double dt_s, F bx_of) {
  playback::Profile p;
  p.source = "orbit.csv";
  for (int i = 0; i < n; ++i) p.samples.push_back({i * dt_s, Vec3(bx_of(i), 10.0, 10.0), i + 2});
  return p;
}

PlaybackPlan plan_of(const playback::Profile& p, double speed) {
  return playback_plan(p, 1, speed, Mat3::Identity() * 40.0, Mat3::Identity(), Vec3::Zero());
}

std::string refusal(const PlaybackPlan& plan, const SupplyFigures& s, double reference_rate_hz = 10.0) {
  try {
    check_playback_pace(plan, s, reference_rate_hz, "lab.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PlaybackPace, EveryRequestOfAnUpdateIsCountedOnItsLink) {
  // bx rises, by and bz stay: per update on link x the setpoint write, the readback the settle
  // polls once, the status read after the change, the readback the engine reads after: 4.
  const PlaybackPace pace = pace_playback(plan_of(profile(10, 1.0, [](int i) { return 1.0 + i; }), 1.0), riden_lab(), 10.0);
  ASSERT_EQ(pace.worst_requests.size(), 4u);
  EXPECT_EQ(pace.worst_requests[0], 4);
  EXPECT_EQ(pace.worst_requests[1], 3) << "y does not change: no setpoint write";
  EXPECT_EQ(pace.worst_requests[3], 0) << "no flip, no relay";
  EXPECT_EQ(pace.flips, 0);
  // 4 requests at 8 per second (the links at once), then a 10 Hz reference reading: well within
  // 1 s, not within the three intervals between them.
  EXPECT_LT(pace.worst_needed_s, 1.0);
  EXPECT_GT(pace.worst_needed_s, 3 / 8.0);
  EXPECT_GT(pace.holdable_speed, 1.0);
  EXPECT_EQ(refusal(plan_of(profile(10, 1.0, [](int i) { return 1.0 + i; }), 1.0), riden_lab()), "");
}

TEST(PlaybackPace, EachSignChangeOfAChannelIsARelayFlip) {
  // bx alternates +5, -5 uT: every update after the first flips x's relay, and x's unit ramps to
  // zero, switches its output off and on around it.
  const auto alternating = profile(6, 1.0, [](int i) { return i % 2 == 0 ? 5.0 : -5.0; });
  const PlaybackPace pace = pace_playback(plan_of(alternating, 1.0), riden_lab(), 10.0);
  EXPECT_EQ(pace.flips, 5);
  EXPECT_EQ(pace.worst_flips, 1);
  EXPECT_EQ(pace.worst_requests[3], 1) << "the relay write";
  EXPECT_GT(pace.worst_requests[0], 5) << "the ramp to zero and the output switched off and on";
  EXPECT_GT(pace.worst_needed_s, 1.0) << "a flip on a link paced at 8 per second takes more than 1 s";

  const std::string e = refusal(plan_of(alternating, 1.0), riden_lab());
  EXPECT_EQ(e.rfind("orbit.csv:", 0), 0u) << e;
  EXPECT_NE(e.find(": t_s = "), std::string::npos) << e;
  EXPECT_NE(e.find("polarity flip"), std::string::npos) << e;
  EXPECT_NE(e.find("raise supply.links.x.max_requests_per_s"), std::string::npos) << e;
  EXPECT_NE(e.find("lab.yaml"), std::string::npos) << e;
  // The speed it names is one the lab keeps.
  EXPECT_LT(pace.holdable_speed, 1.0);
  EXPECT_EQ(refusal(plan_of(alternating, pace.holdable_speed * 0.99), riden_lab()), "");
  // The same magnitudes without the sign changes fit at speed 1.
  EXPECT_EQ(refusal(plan_of(profile(6, 1.0, [](int i) { return i % 2 == 0 ? 5.0 : 6.0; }), 1.0), riden_lab()), "");
}

TEST(PlaybackPace, AnUnpacedLabIsLimitedByTheReferenceReading) {
  SupplyFigures fast;  // one link, unpaced (Modbus TCP on loopback)
  const auto p = profile(5, 0.1, [](int i) { return 1.0 + i; });
  // 0.1 s per update against a 5 Hz reference whose next reading the engine waits for (half a
  // period on average), plus the requests.
  const PlaybackPace pace = pace_playback(plan_of(p, 1.0), fast, 5.0);
  EXPECT_GT(pace.worst_needed_s, 0.10);
  EXPECT_LT(pace.worst_needed_s, 0.11);
  const std::string e = refusal(plan_of(p, 1.0), fast, 5.0);
  EXPECT_NE(e.find("a reference reading (reference.rate_hz"), std::string::npos) << e;
  EXPECT_EQ(refusal(plan_of(p, 0.5), fast, 5.0), "") << "0.2 s per update";
  EXPECT_EQ(refusal(plan_of(p, 1.0), fast, 10.0), "") << "a 10 Hz reference keeps 0.1 s per update";
}

TEST(PlaybackPace, ThePredictionCountsThePlaybacksDuration) {
  test_support::TempDir dir("pace");
  {
    std::ofstream csv(dir.path() / "long.csv");
    csv << "t_s,bx_ut,by_ut,bz_ut\n";
    for (int t = 0; t <= 5400; t += 10) csv << t << ",10,0,0\n";
  }
  const std::string procedure_path = (dir.path() / "p.yaml").string();
  const std::string text =
      "metadata: {name: t}\nsteps:\n  - earth_field: {settle_s: 0}\n  - playback: {profile: long.csv}\n";
  std::ofstream(procedure_path) << text;
  const Procedure p = load_procedure(procedure_path);
  const CampaignEstimate e = estimate_campaign(p, CampaignFigures{});
  ASSERT_EQ(e.steps.size(), 2u);
  EXPECT_EQ(e.steps[1].kind, "playback");
  EXPECT_GT(e.steps[1].seconds, 5400.0);
  EXPECT_LT(e.steps[1].seconds, 5420.0);
  EXPECT_GT(e.total_s, 5400.0);
}

}  // namespace
}  // namespace helmcal::sequencer

// The engine's observer hook: what the live view is told, in what order, and that an observer
// that fails cannot fail the run.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "sequencer/fake_campaign.hpp"
#include "sequencer/run_observer.hpp"

namespace helmcal::sequencer {
namespace {

// Writes each event as one short line, so a test can check the order.
struct Recorder : RunObserver {
  std::vector<std::string> events;
  std::vector<PointEvent> points;
  std::vector<SweepEndEvent> sweep_ends;
  std::vector<std::string> prompts, logs;
  std::string outcome;
  void on_state(const std::string&, const std::string& to, const std::string&) override { events.push_back("state " + to); }
  void on_step(const StepEvent& e) override {
    events.push_back("step " + std::to_string(e.index) + " " + e.name);
    EXPECT_EQ(e.steps, 13);
    EXPECT_NE(e.location.find("engine-test.yaml:"), std::string::npos) << e.location;
  }
  void on_point(const PointEvent& e) override {
    if (events.empty() || events.back() != "points") events.push_back("points");
    points.push_back(e);
  }
  void on_sweep_end(const SweepEndEvent& e) override {
    events.push_back("sweep_end " + e.sweep);
    sweep_ends.push_back(e);
  }
  void on_earth_field(const Vec3&, const Vec3&) override { events.push_back("earth_field"); }
  void on_prompt(const std::string& kind, const std::string& text) override {
    events.push_back("prompt " + kind);
    prompts.push_back(text);
  }
  void on_log(const std::string& level, const std::string& line) override { logs.push_back(level + " " + line); }
  void on_done(const std::string& o, const std::string&, const std::string&) override {
    events.push_back("done " + o);
    outcome = o;
  }
};

TEST(RunObserver, IsToldStepsPointsAndTheEndInOrder) {
  test::FakeCampaign b("observer");
  Recorder r;
  b.observer = &r;
  ASSERT_EQ(b.run(false, {}, /*with_fixture=*/false).outcome, RunState::done);

  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.front(), "state running");
  EXPECT_EQ(r.events.back(), "done done");
  const std::vector<std::string> expected_start{"state running", "step 0 check", "step 1 earth_field", "earth_field",
                                                "step 2 prompt", "prompt confirm", "step 3 self_test",
                                                "step 4 sweep initial", "points", "sweep_end initial"};
  ASSERT_GE(r.events.size(), expected_start.size());
  EXPECT_EQ(std::vector<std::string>(r.events.begin(), r.events.begin() + expected_start.size()), expected_start);

  ASSERT_EQ(r.points.size(), 80u);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    EXPECT_EQ(r.points[i].points_done, static_cast<long>(i) + 1);
    EXPECT_EQ(r.points[i].points_total, 80);
    EXPECT_EQ(r.points[i].sweep_done, static_cast<long>(i % 20) + 1);
    EXPECT_GT(r.points[i].target_sensor_ut.norm(), 1.0);
  }
  ASSERT_EQ(r.sweep_ends.size(), 4u);
  EXPECT_EQ(r.sweep_ends[3].sweep, "x180");
  EXPECT_EQ(r.sweep_ends[3].points, 20);
  // The prompt carries the terminal's text.
  ASSERT_EQ(r.prompts.size(), b.op.prompts.size());
  EXPECT_EQ(r.prompts[0], b.op.prompts[0]);
  // Log lines at info and up, as campaign.log; none of the per-point debug lines.
  bool saw_step_line = false;
  for (const auto& l : r.logs) {
    if (l.find("step 5/13: sweep") != std::string::npos) saw_step_line = true;
    EXPECT_EQ(l.rfind("debug", 0), std::string::npos) << l;
  }
  EXPECT_TRUE(saw_step_line);
}

struct Throwing : RunObserver {
  int point_calls = 0, log_calls = 0;
  void on_point(const PointEvent&) override {
    ++point_calls;
    throw std::runtime_error("observer broke");
  }
  void on_log(const std::string&, const std::string&) override { ++log_calls; }
};

TEST(RunObserver, ThatThrowsIsDroppedAndTheRunLosesNoPoint) {
  test::FakeCampaign b("observer-throws");
  Throwing t;
  b.observer = &t;
  const RunSummary s = b.run();
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;
  EXPECT_EQ(s.points_measured, 80);
  EXPECT_TRUE(b.world.current_a.isZero());
  // Dropped at its first throw: told of no later point, nor any later log line.
  EXPECT_EQ(t.point_calls, 1);
  EXPECT_GT(t.log_calls, 0);
  const std::string log = [&] {
    std::ifstream in(b.dir + "/campaign.log");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  EXPECT_NE(log.find("run observer dropped (observer broke)"), std::string::npos);
}

}  // namespace
}  // namespace helmcal::sequencer

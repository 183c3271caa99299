// The engine against the in-test fake lab: outcomes, safety on every way out, files, resume.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "hardware/hardware_error.hpp"
#include "sequencer/engine.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/fake_campaign.hpp"

namespace helmcal::sequencer {
namespace {

namespace fs = std::filesystem;
using test::FakeFixture;
using test::FakeMagnetometer;
using test::FakeSupply;
using test::FakeWorld;
using test_support::FakeOperator;

using Bench = test::FakeCampaign;

TEST(Engine, CompleteCampaignEndsDoneSafeAndWritesTheRunFolder) {
  Bench b("done");
  const RunSummary s = b.run();
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;
  EXPECT_FALSE(b.world.outputs_on);
  EXPECT_TRUE(b.world.current_a.isZero());
  EXPECT_EQ(s.points_measured, 80);
  EXPECT_EQ(b.fixture.turns, 4);
  EXPECT_FALSE(b.fixture.outputs_on_while_turning);
  for (const char* f : {"measurements.csv", "earth_field.json", "combine.json", "dataset.csv", "calibration.json",
                        "journal.jsonl", "run.json", "campaign.log", "self_test.json"}) {
    EXPECT_TRUE(fs::exists(b.dir + "/" + f)) << f;
  }
  // E_hat = E + reference offset, exactly for a noiseless fake.
  ASSERT_TRUE(s.earth_field);
  EXPECT_LT((s.earth_field->earth_field_ut - (b.world.earth_ut + Vec3(0.2, -0.15, 0.1))).norm(), 1e-9);
  EXPECT_LT((s.earth_field->coil_matrix_ut_per_a - b.world.k).norm(), 1e-9);
  // Four orientations cancel e = -offset; the calibration recovers Table I offsets.
  ASSERT_TRUE(s.calibration);
  const Vec3 a_ut = s.calibration->fit.constants.A * 60.0;
  EXPECT_LT((a_ut - calibration::Constants::paper_table1().A * 60.0).norm(), 0.01);
  std::ifstream run(b.dir + "/run.json");
  const auto j = nlohmann::json::parse(run);
  EXPECT_EQ(j["outcome"], "done");
  EXPECT_EQ(j["metadata"]["name"], "engine-test");
}

TEST(Engine, ThreeOrientationOffsetsKeepAThirdOfTheResidualJointFitRemovesIt) {
  Bench b("combine");
  ASSERT_EQ(b.run().outcome, RunState::done);
  std::ifstream in(b.dir + "/combine.json");
  const auto j = nlohmann::json::parse(in);
  const Vec3 e = -Vec3(0.2, -0.15, 0.1);  // the residual the reference's offset leaves
  const Vec3 a_true = calibration::Constants::paper_table1().A * 60.0;
  std::map<std::string, Vec3> offsets;
  for (const auto& m : j["methods"]) {
    ASSERT_TRUE(m.contains("offsets_ut")) << m.dump();
    offsets[m["method"]] = Vec3(m["offsets_ut"][0], m["offsets_ut"][1], m["offsets_ut"][2]);
  }
  // A' = A - mean(R) e / F: three orientations leave diag(1,-1,-1) e / 3 in the offsets.
  const Vec3 expected3 = a_true + Vec3(e(0), -e(1), -e(2)) / 3.0;
  EXPECT_LT((offsets["three_orientation_average"] - expected3).norm(), 0.005);
  EXPECT_GT((offsets["three_orientation_average"] - a_true).norm(), 0.05);
  EXPECT_LT((offsets["four_orientation_average"] - a_true).norm(), 0.005);
  EXPECT_LT((offsets["joint_fit"] - a_true).norm(), 0.005);
  const auto& joint = j["methods"].back();
  EXPECT_LT((Vec3(joint["residual_field_ut"][0], joint["residual_field_ut"][1], joint["residual_field_ut"][2]) - e).norm(), 0.005);
}

TEST(Engine, AbortMidSweepLeavesCoilsAtZeroWithOutputsOff) {
  Bench b("abort");
  int seen = 0;
  const RunSummary s = b.run(false, [&](int, long) {
    if (++seen == 6) b.irq.request_abort();
  });
  EXPECT_EQ(s.outcome, RunState::aborted);
  EXPECT_FALSE(b.world.outputs_on);
  EXPECT_TRUE(b.world.current_a.isZero());
  EXPECT_EQ(s.points_measured, 6);
  std::ifstream run(b.dir + "/run.json");
  EXPECT_EQ(nlohmann::json::parse(run)["outcome"], "aborted");
}

TEST(Engine, HardwareFailureFailsTheRunSafely) {
  Bench b("fail");
  b.supply.fail_after_sets = 30;
  const RunSummary s = b.run();
  EXPECT_EQ(s.outcome, RunState::failed);
  EXPECT_NE(s.reason.find("tripped"), std::string::npos) << s.reason;
  EXPECT_FALSE(b.world.outputs_on);
  EXPECT_GE(b.supply.deactivations, 1);
}

TEST(Engine, PauseTurnsOutputsOffAndResumesWithoutLosingAPoint) {
  Bench b("pause");
  bool outputs_during_pause = true;
  b.op.resume_answer = true;
  b.op.on_pause = [&] { outputs_during_pause = b.world.outputs_on || !b.world.current_a.isZero(); };
  int seen = 0;
  const RunSummary s = b.run(false, [&](int, long) {
    if (++seen == 4) b.irq.request_pause();
  });
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;
  EXPECT_EQ(b.op.pauses, 1);
  EXPECT_GE(b.supply.activations, 2);  // re-activated after the pause
  for (const auto& [o, pts] : b.points_on_disk()) EXPECT_EQ(pts.size(), 20u) << o;
  EXPECT_FALSE(outputs_during_pause) << "the coils must be at zero with outputs off while paused";
}

TEST(Engine, PauseThenAbortAnswerAborts) {
  Bench b("pause-abort");
  b.op.resume_answer = false;
  const RunSummary s = b.run(false, [&](int, long point) {
    if (point == 2) b.irq.request_pause();
  });
  EXPECT_EQ(s.outcome, RunState::aborted);
  EXPECT_FALSE(b.world.outputs_on);
}

TEST(Engine, ResumeCompletesEveryPointExactlyOnce) {
  Bench b("resume");
  // Abort in the middle of the second sweep.
  int seen_in_second_sweep = 0;
  const RunSummary first = b.run(false, [&](int step, long) {
    if (step == 6 && ++seen_in_second_sweep == 8) b.irq.request_abort();
  });
  ASSERT_EQ(first.outcome, RunState::aborted);
  // A crash between the CSV flush and the journal line leaves rows the journal never confirmed.
  {
    std::ofstream tail(b.dir + "/measurements.csv", std::ios::app);
    tail << "z180,8,0,1,2,3,1,2,3,0,0,0,0,0,0,1,2,3,1,2,3,0,0,2026-01-01T00:00:00.000Z\n";
  }
  b.world.orientation = hardware::Orientation::initial;  // someone moved it meanwhile
  const RunSummary second = b.resume();
  ASSERT_EQ(second.outcome, RunState::done) << second.reason;
  EXPECT_EQ(first.points_measured + second.points_measured, 80);
  for (const auto& [o, pts] : b.points_on_disk()) {
    EXPECT_EQ(pts.size(), 20u) << o;
    EXPECT_EQ(std::set<long>(pts.begin(), pts.end()).size(), 20u) << o << ": a point repeated";
  }
  EXPECT_TRUE(fs::exists(b.dir + "/calibration.json"));
}

TEST(Engine, TwoSensorsResumeWithEveryPointOfEverySensorExactlyOnceAndACalibrationEach) {
  Bench b("two-sensors");
  FakeMagnetometer boom{b.world, true, Vec3::Zero(), 0.05};
  b.second_sensor = &boom;
  int seen_in_second_sweep = 0;
  const RunSummary first = b.run(false, [&](int step, long) {
    if (step == 6 && ++seen_in_second_sweep == 8) b.irq.request_abort();
  });
  ASSERT_EQ(first.outcome, RunState::aborted);
  const RunSummary second = b.resume();
  ASSERT_EQ(second.outcome, RunState::done) << second.reason;
  const auto on_disk = b.points_on_disk();
  ASSERT_EQ(on_disk.size(), 8u) << "two sensors by four orientations";
  for (const auto& [key, pts] : on_disk) {
    EXPECT_EQ(pts.size(), 20u) << key;
    EXPECT_EQ(std::set<long>(pts.begin(), pts.end()).size(), 20u) << key << ": a point repeated";
  }
  for (const char* name : {"adcs", "boom"}) {
    for (const char* file : {"calibration.json", "combine.json", "dataset.csv", "self_test.json"}) {
      EXPECT_TRUE(fs::exists(fs::path(b.dir) / "sensors" / name / file)) << name << "/" << file;
    }
  }
  // The primary's calibration is also the run's.
  const auto text = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(text(fs::path(b.dir) / "calibration.json"), text(fs::path(b.dir) / "sensors/adcs/calibration.json"));
  EXPECT_NE(text(fs::path(b.dir) / "sensors/boom/calibration.json"), text(fs::path(b.dir) / "calibration.json"))
      << "boom's own noise gives its own fit";
}

// A sensor that fails after `good_reads` reads and stays failed, as an unplugged one does.
class UnpluggedAfter : public FakeMagnetometer {
 public:
  UnpluggedAfter(FakeWorld& w, int good_reads) : FakeMagnetometer(w, true), left_(good_reads) {}
  std::string open() override {
    ++opens;
    if (left_ <= 0) throw hardware::HardwareError("fake boom: cannot open (unplugged)");
    return FakeMagnetometer::open();
  }
  hardware::MagSample read(std::chrono::milliseconds timeout) override {
    if (left_-- <= 0) throw hardware::HardwareError("fake boom: no sample (unplugged)");
    return FakeMagnetometer::read(timeout);
  }
  int opens = 0;

 private:
  int left_;
};

TEST(Engine, AnOptionalSensorLeftOutStaysOutWhenTheRunIsResumed) {
  Bench b("left-out", "metadata: {name: left-out}\nsensors: {adcs: {}, boom: {optional: true}}");
  UnpluggedAfter boom{b.world, 2 * 10 + 1};  // ten points of the first sweep, then gone
  b.second_sensor = &boom;
  int points_in_second_sweep = 0;
  const RunSummary first = b.run(false, [&](int step, long) {
    if (step == 6 && ++points_in_second_sweep == 5) b.irq.request_abort();
  });
  ASSERT_EQ(first.outcome, RunState::aborted) << first.reason;
  const int opens_before = boom.opens;
  const RunSummary second = b.resume();
  ASSERT_EQ(second.outcome, RunState::done) << second.reason;
  EXPECT_EQ(boom.opens, opens_before) << "the left-out sensor was opened again";
  const auto on_disk = b.points_on_disk();
  EXPECT_EQ(on_disk.at("boom initial").size(), 10u);
  EXPECT_EQ(on_disk.count("boom z180"), 0u) << "sampled again after it was left out";
  for (const char* o : {"initial", "z180", "y180", "x180"}) EXPECT_EQ(on_disk.at(std::string("adcs ") + o).size(), 20u) << o;
  std::ifstream in(fs::path(b.dir) / "sensors.json");
  const std::string sensors((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(sensors.find("left out"), std::string::npos) << sensors;
  EXPECT_TRUE(fs::exists(fs::path(b.dir) / "sensors/adcs/calibration.json"));
}

// A power cut after points were confirmed: the csv (appended without a sync) lost its last
// rows, the journal (synced) has them. Resume restores them and measures nothing twice.
TEST(Engine, ResumeRestoresConfirmedRowsTheCsvLost) {
  Bench b("lost-rows");
  int seen = 0;
  const RunSummary first = b.run(false, [&](int step, long) {
    if (step == 6 && ++seen == 5) b.irq.request_abort();
  });
  ASSERT_EQ(first.outcome, RunState::aborted);
  const std::string csv = b.dir + "/measurements.csv";
  std::string before;
  {
    std::ifstream in(csv, std::ios::binary);
    before.assign(std::istreambuf_iterator<char>(in), {});
  }
  fs::resize_file(csv, before.size() - 300);  // several rows, the last one cut in the middle
  const RunSummary second = b.resume();
  ASSERT_EQ(second.outcome, RunState::done) << second.reason;
  EXPECT_EQ(first.points_measured + second.points_measured, 80);
  std::string after;
  {
    std::ifstream in(csv, std::ios::binary);
    after.assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_EQ(after.substr(0, before.size()), before) << "the restored rows differ from those first written";
  for (const auto& [o, pts] : b.points_on_disk()) {
    EXPECT_EQ(pts.size(), 20u) << o;
    EXPECT_EQ(std::set<long>(pts.begin(), pts.end()).size(), 20u) << o << ": a point repeated";
  }
}

TEST(Engine, ResumeRefusesAChangedProcedureOrConfig) {
  Bench b("refuse");
  b.run(false, [&](int, long) { b.irq.request_abort(); });
  Procedure changed = parse_procedure(test::fake_campaign_text("metadata: {name: engine-test}") + "\n# edited\n", "engine-test.yaml");
  EXPECT_THROW(check_resumable(b.dir, changed, "lab: fake"), InputError);
  EXPECT_THROW(check_resumable(b.dir, b.procedure, "lab: other"), InputError);
  EXPECT_NO_THROW(check_resumable(b.dir, b.procedure, "lab: fake"));
}

TEST(Engine, WithoutAFixtureTheOperatorConfirmsAndDecliningAborts) {
  Bench b("operator");
  b.op.confirm_answer = false;
  const RunSummary s = b.run(false, {}, /*with_fixture=*/false);
  EXPECT_EQ(s.outcome, RunState::aborted);
  ASSERT_EQ(b.op.prompts.size(), 1u);
  EXPECT_NE(b.op.prompts[0].find("initial position"), std::string::npos) << b.op.prompts[0];
  EXPECT_FALSE(b.world.outputs_on);
}

// The settle waits and every time the engine records run on the injected clock: with a
// ManualClock, a campaign with 4 minutes of settling runs at once and its stamps are the clock's.
TEST(Engine, SettlingAndTimeStampsRunOnTheInjectedClock) {
  Bench b("clock");
  b.procedure = parse_procedure(R"(
metadata: {name: engine-clock}
steps:
  - check
  - earth_field: {current_a: 0.5, samples: 2, settle_s: 5, verify_ut: [[0, 0, 0]], max_error_ut: 0.01}
  - prompt: {message: mount, orientation: initial}
  - sweep: {orientation: initial, points: 20, samples: 2, settle_s: 10}
)", "engine-clock.yaml");
  ManualClock clock;
  b.clock = &clock;
  const RunSummary s = b.run();
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;
  EXPECT_EQ(s.sweep_timing.points, 20);
  EXPECT_EQ(s.sweep_timing.settle, std::chrono::seconds(200)) << "20 points of 10 s, on the clock, exactly";
  EXPECT_GE(clock.elapsed(), std::chrono::seconds(200) + std::chrono::seconds(5)) << "and the earth_field settles";
  std::ifstream run(b.dir + "/run.json");
  const auto j = nlohmann::json::parse(run);
  EXPECT_EQ(j["started"], "2026-01-01T00:00:00.000Z") << "the ManualClock's wall time";
  EXPECT_EQ(j["ended"].get<std::string>().substr(0, 15), "2026-01-01T00:0") << j["ended"];
  EXPECT_NE(j["ended"], j["started"]);
}

}  // namespace
}  // namespace helmcal::sequencer

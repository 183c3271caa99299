// The step runners alone, without the engine: each takes what it needs and returns its result.
// The lab-facing runners reach the outputs only through a StepControl (here one that records
// what it was asked); combine and calibrate are plain computation on sweeps made from the
// model with a known truth.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibration/constants.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/sphere_points.hpp"
#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "runfolder/earth_field_file.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/calibrate_dataset.hpp"
#include "sequencer/calibrate_options.hpp"
#include "sequencer/combine_sweeps.hpp"
#include "sequencer/fake_lab.hpp"
#include "sequencer/progress.hpp"
#include "sequencer/step_runners.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace {

namespace fs = std::filesystem;

// Records what a runner asked of the engine. It turns the outputs on and off in the fake world
// as the engine would, and never waits.
class RecordingControl : public StepControl {
 public:
  explicit RecordingControl(test::FakeSupply& supply) : supply_(supply) {}
  void safe_point(const std::string&) override { ++safe_points; }
  void sleep(Millis) override {}
  void throw_if_aborted() override {}
  void outputs_on() override {
    if (!on_) supply_.activate();
    on_ = true;
  }
  void outputs_off(const char*) override {
    supply_.deactivate();
    on_ = false;
  }
  bool outputs_are_on() const override { return on_; }
  void confirm(const std::string&, std::optional<Orientation>) override { ++confirms; }
  // The reference as the monitor: where it was moved to, and whether the outputs were on then.
  void move_reference(const std::string&, const Vec3& position_coil_m) override {
    outputs_off("moving the reference");
    moves.push_back(position_coil_m);
    if (on_move) on_move();
  }
  std::vector<Vec3> moves;
  std::function<void()> on_move;  // what the move changes in the fake world
  void notify(const std::function<void(RunObserver&)>& call) override {
    RunObserver nobody;
    call(nobody);
  }
  void record_point(int, const std::string& sweep, long point, const std::string& rows_csv) override {
    recorded.push_back(point);
    sweeps.insert(sweep);
    rows_recorded += static_cast<long>(std::count(rows_csv.begin(), rows_csv.end(), '\n'));
  }
  void sync_measurements() override { ++syncs; }
  void point_done(int, long point) override { done.push_back(point); }

  int safe_points = 0, confirms = 0, syncs = 0;
  long rows_recorded = 0;
  std::vector<long> recorded, done;
  std::set<std::string> sweeps;

 private:
  test::FakeSupply& supply_;
  bool on_ = false;
};

struct RunnerBench {
  test::FakeWorld world;
  test::FakeSupply supply{world};
  test::FakeMagnetometer sensor{world, true};
  test::FakeMagnetometer reference{world, false, Vec3(0.2, -0.15, 0.1)};
  EngineLab lab{&supply, &sensor, &reference, nullptr, Mat3::Identity() * 40.0, 100.0, {}};
  std::shared_ptr<spdlog::logger> log =
      std::make_shared<spdlog::logger>("runners", std::make_shared<spdlog::sinks::null_sink_mt>());
  Progress progress{false, stderr, log};
  RecordingControl control{supply};
  test_support::TempDir dir{"runners"};
  StepContext context() {
    return StepContext{lab, real_clock(), *log, progress, control, dir.path().string(), "lab.yaml", "lab: text"};
  }
};

TEST(StepRunners, EarthFieldReturnsTheEstimateItMeasuredAndLeavesTheCoilsAtZero) {
  RunnerBench b;
  StepContext ctx = b.context();
  const EarthFieldOutcome out = run_earth_field(EarthFieldStep{}, ctx);
  // E_hat = E + the reference's offset, K as the world has it: exact for a noiseless fake.
  EXPECT_LT((out.coils.earth_field_ut - (b.world.earth_ut + Vec3(0.2, -0.15, 0.1))).norm(), 1e-9);
  EXPECT_LT((out.coils.matrix_used_ut_per_a - b.world.k).norm(), 1e-9);
  EXPECT_LT(out.max_verification_error_ut, 1e-6);
  EXPECT_TRUE(b.world.current_a.isZero());
  EXPECT_EQ(b.control.safe_points, 6 + 4);  // each reversal and each verification vector
  EXPECT_TRUE(fs::exists(b.dir.path() / "earth_field.json"));
  EXPECT_TRUE(fs::exists(b.dir.path() / "cage.json"));
  for (const auto& c : out.checks) EXPECT_TRUE(c.passed) << c.name << ": " << c.detail;
}

TEST(StepRunners, EarthFieldWithTheReferenceAsTheMonitorMeasuresAtTheCentreThenMovesItAndMeasuresThere) {
  RunnerBench b;
  b.lab.monitor = &b.reference;
  b.lab.monitor_is_reference = true;
  b.lab.monitor_position_m = Vec3(0.22, 0.0, -0.18);
  const Mat3 k_centre = b.world.k;
  // At the monitor's place the coils make less field, and the room's field is another.
  b.control.on_move = [&] {
    b.world.k *= 0.9;
    b.world.earth_ut += Vec3(0.5, -0.3, 0.2);
  };
  StepContext ctx = b.context();
  const EarthFieldOutcome out = run_earth_field(EarthFieldStep{}, ctx);
  ASSERT_EQ(b.control.moves.size(), 1u);
  EXPECT_EQ(b.control.moves[0], b.lab.monitor_position_m);
  // E, K and the verification before the move; E_m and K_m after it.
  EXPECT_LT((out.coils.matrix_used_ut_per_a - k_centre).norm(), 1e-9);
  EXPECT_LT(out.max_verification_error_ut, 1e-6);
  ASSERT_TRUE(out.coils.monitor.has_value());
  EXPECT_LT((out.coils.monitor->coil_matrix_ut_per_a - 0.9 * k_centre).norm(), 1e-9);
  EXPECT_LT((out.coils.monitor->earth_field_ut - (b.world.earth_ut + Vec3(0.2, -0.15, 0.1))).norm(), 1e-9);
  EXPECT_TRUE(b.world.current_a.isZero());
  EXPECT_EQ(b.control.safe_points, 6 + 4 + 6);
  std::ifstream in(b.dir.path() / "earth_field.json");
  const runfolder::EarthFieldFile file = nlohmann::json::parse(in).get<runfolder::EarthFieldFile>();
  ASSERT_TRUE(file.monitor.has_value());
  EXPECT_TRUE(file.monitor->is_reference);
  EXPECT_EQ(file.monitor->reversals.size(), 6u);
  EXPECT_EQ(file.reversals.size(), 6u);
  EXPECT_EQ(file.monitor->position_m, b.lab.monitor_position_m);
}

TEST(StepRunners, EarthFieldDoesNotAskForTheMoveWhenAFailedCheckStopsTheRun) {
  RunnerBench b;
  b.lab.monitor = &b.reference;
  b.lab.monitor_is_reference = true;
  b.lab.monitor_position_m = Vec3(0.22, 0.0, -0.18);
  StepContext ctx = b.context();
  EarthFieldStep step;
  step.matrix_tolerance = 1e-6;  // fails: the world's K is not the configured 40 uT/A identity
  const EarthFieldOutcome out = run_earth_field(step, ctx);
  EXPECT_TRUE(b.control.moves.empty());
  EXPECT_FALSE(out.coils.monitor.has_value());
  EXPECT_THROW(enforce_earth_field_checks(step, out, *b.log), JobError);
}

TEST(StepRunners, EarthFieldChecksFailTheStepOnlyWhenItSaysSo) {
  RunnerBench b;
  StepContext ctx = b.context();
  EarthFieldStep step;
  step.matrix_tolerance = 1e-6;  // K of the world differs from the configured 40 uT/A identity
  const EarthFieldOutcome out = run_earth_field(step, ctx);
  EXPECT_THROW(enforce_earth_field_checks(step, out, *b.log), JobError);
  step.fail_on_check = false;
  EXPECT_NO_THROW(enforce_earth_field_checks(step, out, *b.log));
}

TEST(StepRunners, SweepRecordsEveryPointItMeasuresAndKeepsTheRestoredOnes) {
  RunnerBench b;
  StepContext ctx = b.context();
  const CoilModel coils{b.world.earth_ut, b.world.k, std::nullopt};
  SweepStep step;
  step.points = 6;
  step.samples = 2;
  step.settle = Millis(0);
  // A resumed sweep: points 1 and 4 are already on disk.
  calibration::OrientationSweep restored;
  for (long p : {1L, 4L}) restored.points.push_back({p, Vec3(1, 2, 3), {Vec3(1, 2, 3)}});
  const SweepOutcome out = run_sweep(3, step, SweepInputs{coils, {{"sensor", restored}}, {1, 4}, std::nullopt, {}, {}, {}}, ctx);

  std::vector<long> recorded = b.control.recorded;
  std::sort(recorded.begin(), recorded.end());
  EXPECT_EQ(recorded, (std::vector<long>{0, 2, 3, 5}));
  EXPECT_EQ(b.control.done.size(), 4u);
  EXPECT_EQ(b.control.rows_recorded, 4 * 2);
  EXPECT_EQ(b.control.syncs, 1);
  EXPECT_EQ(b.control.sweeps, (std::set<std::string>{"initial"}));
  ASSERT_EQ(out.sweeps.size(), 1u);
  const calibration::OrientationSweep& sweep = out.sweeps.at("sensor");
  ASSERT_EQ(sweep.points.size(), 6u);
  for (long p = 0; p < 6; ++p) EXPECT_EQ(sweep.points[static_cast<std::size_t>(p)].point, p);
  EXPECT_EQ(out.timing.points, 4);
  // The field the sensor was given is the target: the coils made R b with E compensated.
  const auto directions = calibration::equal_area_points(6);
  const calibration::PointSamples& p0 = sweep.points[0];
  EXPECT_LT((p0.target_ut - 60.0 * directions[0]).norm(), 1e-12);
  const Vec3 seen = calibration::distort(calibration::Constants::paper_table1(), p0.target_ut / 60.0) * 60.0;
  EXPECT_LT((p0.readings_ut.at(0) - seen).norm(), 1e-9);
}

// A sensor that fails after `good_reads` reads, as an unplugged one does.
class FailingMagnetometer : public test::FakeMagnetometer {
 public:
  FailingMagnetometer(test::FakeWorld& w, int good_reads) : FakeMagnetometer(w, true), left_(good_reads) {}
  hardware::MagSample read(std::chrono::milliseconds timeout) override {
    if (left_-- <= 0) throw hardware::HardwareError("fake boom: no sample (unplugged)");
    return FakeMagnetometer::read(timeout);
  }

 private:
  int left_;
};

TEST(StepRunners, SweepSamplesEverySensorAtEachPointInOneRecord) {
  RunnerBench b;
  test::FakeMagnetometer boom{b.world, true};
  b.lab.sensors = {{"adcs", &b.sensor}, {"boom", &boom}};
  StepContext ctx = b.context();
  SweepStep step;
  step.points = 5;
  step.samples = 3;
  step.settle = Millis(0);
  const SweepOutcome out =
      run_sweep(1, step, SweepInputs{.coils = CoilModel{b.world.earth_ut, b.world.k, std::nullopt}, .sweeps = {}, .done = {}, .figures = {}, .sensors = {}, .optional_sensors = {}, .ambient = {}}, ctx);
  EXPECT_EQ(b.control.recorded.size(), 5u) << "one record per point, both sensors' rows in it";
  EXPECT_EQ(b.control.rows_recorded, 5 * 3 * 2);
  ASSERT_EQ(out.sweeps.size(), 2u);
  for (const char* name : {"adcs", "boom"}) {
    const calibration::OrientationSweep& sweep = out.sweeps.at(name);
    ASSERT_EQ(sweep.points.size(), 5u) << name;
    for (const auto& p : sweep.points) EXPECT_EQ(p.readings_ut.size(), 3u) << name;
  }
  EXPECT_TRUE(out.dropped.empty());
}

TEST(StepRunners, AFailingSensorStopsTheSweepSayingWhatToDoUnlessItIsOptional) {
  for (const bool optional : {false, true}) {
    RunnerBench b;
    FailingMagnetometer boom{b.world, 7};  // two points of three samples, then one good read
    b.lab.sensors = {{"adcs", &b.sensor}, {"boom", &boom}};
    StepContext ctx = b.context();
    SweepStep step;
    step.points = 6;
    step.samples = 3;
    step.settle = Millis(0);
    SweepInputs in{.coils = CoilModel{b.world.earth_ut, b.world.k, std::nullopt}, .sweeps = {}, .done = {}, .figures = {}, .sensors = {}, .optional_sensors = {}, .ambient = {}};
    if (optional) in.optional_sensors = {"boom"};
    if (!optional) {
      try {
        run_sweep(1, step, in, ctx);
        FAIL() << "a required sensor failed and the sweep went on";
      } catch (const hardware::HardwareError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("sensor boom failed"), std::string::npos) << what;
        EXPECT_NE(what.find("sensors: {boom: {optional: true}}"), std::string::npos) << what;
      }
      EXPECT_EQ(b.control.recorded.size(), 2u) << "the points before the failure are recorded, not the failed one";
      continue;
    }
    const SweepOutcome out = run_sweep(1, step, in, ctx);
    EXPECT_EQ(out.dropped, std::vector<std::string>{"boom"});
    EXPECT_EQ(b.control.recorded.size(), 6u);
    EXPECT_EQ(b.control.rows_recorded, 2 * 3 * 2 + 4 * 3) << "boom's rows up to its failure, adcs's all";
    EXPECT_EQ(out.sweeps.at("adcs").points.size(), 6u);
    EXPECT_EQ(out.sweeps.at("boom").points.size(), 2u);
  }
}

// Sweeps as the sensor would record them in each orientation: it sees R^T (R b + e) = b + R^T e
// through the Table I distortion, for a residual field e the earth_field step left.
std::map<Orientation, calibration::OrientationSweep> model_sweeps(const Vec3& e_ut,
                                                                  std::initializer_list<Orientation> orientations) {
  const auto k = calibration::Constants::paper_table1();
  const auto directions = calibration::equal_area_points(60);
  std::map<Orientation, calibration::OrientationSweep> out;
  for (Orientation o : orientations) {
    calibration::OrientationSweep s{std::string(hardware::to_string(o)), hardware::rotation(o), {}};
    for (std::size_t p = 0; p < directions.size(); ++p) {
      const Vec3 b = 60.0 * directions[p];
      const Vec3 seen = b + s.rotation.transpose() * e_ut;
      s.points.push_back({static_cast<long>(p), b, {calibration::distort(k, seen / 60.0) * 60.0}});
    }
    out[o] = s;
  }
  return out;
}

TEST(CombineSweeps, FindsTheResidualFieldAndAveragesAsTheStepAsks) {
  const Vec3 e_ut(0.3, -0.6, 0.9);
  const auto sweeps =
      model_sweeps(e_ut, {Orientation::initial, Orientation::z180, Orientation::y180, Orientation::x180});
  CombineStep step;
  step.use = CombineMethod::four_orientation_average;
  const calibration::CalibrationOptions opts = calibration_options(std::nullopt, 60.0);
  const CombineOutcome out = combine_sweeps(step, sweeps, opts);
  ASSERT_TRUE(out.file.residual_field_ut);
  EXPECT_EQ(out.file.residual_field_source, "joint_fit");
  EXPECT_LT((*out.file.residual_field_ut - e_ut).norm(), 1e-3);
  EXPECT_EQ(out.dataset.size(), 60u);
  // Four orientations cancel e: their offsets are Table I's.
  const Vec3 a_true_ut = calibration::Constants::paper_table1().A * 60.0;
  bool found_four = false;
  for (const auto& m : out.file.methods) {
    if (m.method != "four_orientation_average") continue;
    found_four = true;
    ASSERT_TRUE(m.offsets_ut);
    EXPECT_LT((*m.offsets_ut - a_true_ut).norm(), 0.01);
  }
  EXPECT_TRUE(found_four);
  // Plain computation: the same sweeps give the same file.
  EXPECT_EQ(runfolder::file_text(combine_sweeps(step, sweeps, opts).file), runfolder::file_text(out.file));
}

TEST(CombineSweeps, RefusesWhenTheAverageItIsToUseHasNoSweep) {
  const auto sweeps = model_sweeps(Vec3::Zero(), {Orientation::initial, Orientation::z180, Orientation::y180});
  CombineStep step;
  step.use = CombineMethod::four_orientation_average;
  EXPECT_THROW(combine_sweeps(step, sweeps, calibration_options(std::nullopt, 60.0)), JobError);
}

TEST(CalibrateDataset, RecoversTheModelAndAddsTheVectorMethodWhenAsked) {
  const auto sweeps =
      model_sweeps(Vec3::Zero(), {Orientation::initial, Orientation::z180, Orientation::y180, Orientation::x180});
  CombineStep combine;
  combine.use = CombineMethod::four_orientation_average;
  const auto dataset = combine_sweeps(combine, sweeps, calibration_options(std::nullopt, 60.0)).dataset;
  CalibrateStep step;
  step.method = "vector";
  const CalibrateOutcome out = calibrate_dataset(step, dataset, sweeps, calibration_options(step, 60.0));
  EXPECT_TRUE(out.notes.empty());
  EXPECT_LT((out.report.fit.constants.A - calibration::Constants::paper_table1().A).norm() * 60.0, 0.01);
  ASSERT_TRUE(out.report.vector);
  EXPECT_LT(out.report.vector->rotation_angle_deg, 0.01);
  step.method = "scalar";
  EXPECT_FALSE(calibrate_dataset(step, dataset, sweeps, calibration_options(step, 60.0)).report.vector);
}

TEST(CalibrateDataset, WithoutCombineTheDatasetIsTheLastSweepBeforeTheStep) {
  const auto sweeps = model_sweeps(Vec3::Zero(), {Orientation::initial, Orientation::z180});
  Procedure procedure;
  SweepStep first, second;
  second.orientation = Orientation::z180;
  procedure.steps = {{"a", first}, {"b", second}, {"c", CalibrateStep{}}};
  const auto dataset = last_sweep_dataset(procedure, 2, sweeps);
  ASSERT_TRUE(dataset);
  ASSERT_EQ(dataset->size(), 60u);
  // z180's readings, in the sensor frame as recorded.
  EXPECT_TRUE((*dataset)[0].reading_ut == sweeps.at(Orientation::z180).points[0].readings_ut[0]);
  EXPECT_FALSE(last_sweep_dataset(procedure, 0, sweeps));
}

}  // namespace
}  // namespace helmcal::sequencer

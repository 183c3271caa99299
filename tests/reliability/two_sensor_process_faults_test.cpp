// Process faults of a campaign that calibrates two magnetometers at once: a `helmcal run`
// subprocess of a small two-sensor procedure drives a `helmcal simulate` subprocess of the
// two-sensor lab (config/simulated-two-sensors.yaml: `adcs`, an HMC5883L bridge, the primary, and
// `boom`, a line-format RM3100). Each point's rows of both sensors are one journal record, so a
// kill, or a sensor failing mid-sweep, must leave measurements.csv with whole points of both
// sensors, never one sensor's rows of a point without the other's; after `--resume` every
// (sensor, orientation, point, sample) is there exactly once.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "hardware/sim/sim_control_client.hpp"
#include "runfolder/sensors_file.hpp"
#include "tests/reliability/campaign_rig.hpp"
#include "tests/reliability/simulator_process.hpp"
#include "tests/support/csv_rows.hpp"

// Named: the test folder builds as one unit, and the one-sensor process faults' helpers are in
// an unnamed namespace of their own.
namespace two_sensor_process_faults {

using namespace helmcal;
using namespace helmcal::reliability;
using namespace helmcal::test_support;
namespace fs = std::filesystem;

constexpr int kWatchdogMs = 300;
constexpr int kPoints = 12;
constexpr int kOrientations = 2;
const std::vector<std::string> kSensors{"adcs", "boom"};

// The shipped two-sensor lab, made fast (both sensors), with the supply's watchdog at
// kWatchdogMs: the same supply settings as the one-sensor process faults.
void write_fast_two_sensor_config(const fs::path& path) {
  YAML::Node doc = fast_sim_config("simulated-two-sensors.yaml", "simulated-supply.yaml");
  doc["supply"]["watchdog"]["table"] = "holding";
  doc["supply"]["watchdog"]["address"] = 4;
  doc["supply"]["watchdog"]["timeout_ms"] = kWatchdogMs;
  doc["supply"]["watchdog"]["ms_per_count"] = 1;
  doc["supply"]["limits"]["max_slew_a_per_s"] = 500;
  doc["supply"]["link"]["response_timeout_ms"] = 500;
  doc["simulation"]["supply"]["slew_a_per_s"] = 2000;
  write_yaml(path, doc);
}

// Two orientations of kPoints each; a sample waits at most 0.5 s, so a sensor that is gone is
// found out within a point or two.
std::string procedure_text(const std::string& sensors) {
  RigProcedure p;
  p.name = "two-sensor-process-faults";
  p.points = kPoints;
  p.settle_s = 0.02;
  p.sample_timeout_s = 0.5;
  return campaign_procedure_text(p, sensors);
}

using PointKey = std::pair<std::string, long>;                   // orientation, point
using SampleKey = std::tuple<std::string, std::string, long, int>;  // sensor, orientation, point, sample

// Each (orientation, point) in the file, with the samples of each sensor there; a row seen twice
// fails the test.
std::map<PointKey, std::map<std::string, std::set<int>>> points_by_sensor(const std::vector<runfolder::MeasurementRow>& rows) {
  std::map<PointKey, std::map<std::string, std::set<int>>> out;
  std::set<SampleKey> seen;
  for (const auto& r : rows) {
    EXPECT_TRUE(seen.insert(SampleKey{r.sensor, r.orientation, r.point, r.sample}).second)
        << r.sensor << " " << r.orientation << " point " << r.point << " sample " << r.sample << " twice";
    out[{r.orientation, r.point}][r.sensor].insert(r.sample);
  }
  return out;
}

// Every point on disk has all the samples of every one of `sensors`: no point half recorded.
void expect_whole_points(const std::map<PointKey, std::map<std::string, std::set<int>>>& points,
                         const std::vector<std::string>& sensors) {
  for (const auto& entry : points) {
    for (const std::string& sensor : sensors) {
      const auto it = entry.second.find(sensor);
      const std::size_t samples = it == entry.second.end() ? 0 : it->second.size();
      EXPECT_EQ(samples, static_cast<std::size_t>(kSamplesPerPoint))
          << entry.first.first << " point " << entry.first.second << " has " << samples << " samples of " << sensor;
    }
    EXPECT_EQ(entry.second.size(), sensors.size()) << entry.first.first << " point " << entry.first.second;
  }
}

class TwoSensorProcessFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    write_fast_two_sensor_config(dir.path() / "sim.yaml");
    nlohmann::json endpoints;
    ASSERT_NO_FATAL_FAILURE(start_simulate_process(dir.path(), dir.path() / "sim.yaml", simulator, endpoints));
    control = std::make_unique<sim::SimControlClient>(endpoints.at("control").get<std::string>());
  }
  void TearDown() override {
    if (HasFailure()) {
      dir.keep();  // what the runs left, for a look
      std::cerr << "run folders left in " << dir.path() << "\n";
    }
    if (!row.empty()) {
      fs::create_directories("fault_matrix");
      std::ofstream("fault_matrix/" + row_file + ".md") << row << (HasFailure() ? "FAIL" : "pass") << " |\n";
    }
    if (simulator) {
      simulator->signal(SIGINT);
      simulator->wait(10s);
    }
  }

  void write_procedure(const std::string& sensors) { std::ofstream(dir.path() / "procedure.yaml") << procedure_text(sensors); }

  std::unique_ptr<BackgroundProcess> start_run(const std::vector<std::string>& extra) {
    std::vector<std::string> args{HELMCAL_BINARY, "run", (dir.path() / "procedure.yaml").string(), "--config",
                                  (dir.path() / "lab.yaml").string(), "--yes"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<BackgroundProcess>(args, dir.path(), dir.path() / ("run-" + std::to_string(++runs) + ".log"));
  }

  // Waits until the campaign has recorded at least `points` points of both sensors.
  bool wait_for_points(const BackgroundProcess& run, long points) {
    const long rows = points * kSamplesPerPoint * static_cast<long>(kSensors.size());
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < deadline && !run.exited()) {
      if (csv_data_rows(run_dir / "measurements.csv") >= rows) return true;
      std::this_thread::sleep_for(2ms);
    }
    return false;
  }

  void expect_supply_safe(std::chrono::milliseconds within) {
    const auto deadline = std::chrono::steady_clock::now() + within;
    sim::SimSupplyState s = control->supply_state();
    while ((s.outputs_on || s.output_a.cwiseAbs().maxCoeff() > 1e-3) && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(10ms);
      s = control->supply_state();
    }
    EXPECT_FALSE(s.outputs_on);
    EXPECT_LT(s.output_a.cwiseAbs().maxCoeff(), 1e-3) << s.output_a.transpose();
    last_state = s;
  }

  std::vector<runfolder::MeasurementRow> measurements() {
    std::vector<runfolder::MeasurementRow> rows;
    EXPECT_NO_THROW(rows = runfolder::read_measurements((run_dir / "measurements.csv").string()));
    return rows;
  }

  // After an interrupted first run: only whole rows, and every point on disk whole for both sensors.
  void expect_whole_points_on_disk() {
    expect_complete_rows(run_dir / "measurements.csv");
    expect_whole_points(points_by_sensor(measurements()), kSensors);
  }

  // `helmcal run --resume`, then every (sensor, orientation, point, sample) of the campaign once.
  void resume_and_check() {
    auto resumed = start_run({"--resume", run_dir.string()});
    const ExitStatus st = resumed->wait(120s);
    EXPECT_FALSE(resumed->timed_out()) << resumed->output();
    EXPECT_EQ(st.code, 0) << resumed->output();
    expect_supply_safe(2s);
    expect_complete_rows(run_dir / "measurements.csv");
    const std::vector<runfolder::MeasurementRow> rows = measurements();
    const auto points = points_by_sensor(rows);
    expect_whole_points(points, kSensors);
    EXPECT_EQ(points.size(), static_cast<std::size_t>(kOrientations * kPoints));
    EXPECT_EQ(rows.size(), kSensors.size() * kOrientations * kPoints * kSamplesPerPoint);
  }

  TempDir dir{"two-sensor-process"};
  fs::path run_dir = dir.path() / "run";
  std::unique_ptr<BackgroundProcess> simulator;
  std::unique_ptr<sim::SimControlClient> control;
  sim::SimSupplyState last_state;
  int runs = 0;
  std::string row_file;  // this case's row of the fault-matrix table (scripts/fault-matrix.sh)
  std::string row;
};

TEST_F(TwoSensorProcessFaults, SigkillMidSweepResumesWithEveryPointOfEverySensorOnce) {
  row_file = "two_sensors_sigkill__mid_sweep";
  row = "| two_sensors_sigkill | mid-sweep (3rd point, sensors adcs and boom) | SIGKILL of the `helmcal run` process | "
        "stopped; the device watchdog (300 ms) turns the outputs off | killed; outputs off, every point on disk "
        "whole for both sensors | `helmcal run --resume`, every point of every sensor once | ";
  write_procedure("{adcs: {}, boom: {}}");
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_points(*run, 3)) << run->output();
  const sim::SimSupplyState before = control->supply_state();
  run->signal(SIGKILL);
  const ExitStatus st = run->wait(5s);
  EXPECT_EQ(st.signal, SIGKILL);
  EXPECT_TRUE(before.outputs_on) << "the kill did not land mid-sweep";
  expect_supply_safe(std::chrono::milliseconds(kWatchdogMs * 3 + 1000));
  EXPECT_TRUE(last_state.status_bits & (1u << 3)) << "watchdog-expired bit not set: status " << last_state.status_bits;
  expect_whole_points_on_disk();
  resume_and_check();
}

TEST_F(TwoSensorProcessFaults, ARequiredSensorUnpluggedMidSweepStopsTheCampaignSafelyAndResumeCompletes) {
  row_file = "two_sensors_required_unplugged__mid_sweep";
  row = "| two_sensors_required_unplugged | mid-sweep (after the 3rd point) | the second sensor (`boom`, required) "
        "unplugged and left so | stopped safely, the message names the sensor and says what to do | failed; outputs "
        "off at 0 A, no partial point | replugged, `helmcal run --resume`, every point of every sensor once | ";
  write_procedure("{adcs: {}, boom: {}}");
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_points(*run, 3)) << run->output();
  sim::SimSerialFaults unplug;
  unplug.unplugged = true;
  control->set_sensor_faults("boom", unplug);
  const ExitStatus st = run->wait(60s);
  EXPECT_FALSE(run->timed_out()) << run->output();
  EXPECT_NE(st.code, 0) << run->output();
  EXPECT_NE(st.code, -1) << "ended by a signal, not by the engine";
  const std::string out = run->output();
  EXPECT_NE(out.find("sensor boom failed at sweep"), std::string::npos) << out;
  EXPECT_NE(out.find("helmcal run --resume"), std::string::npos) << out;
  EXPECT_NE(out.find("optional: true"), std::string::npos) << out;
  expect_supply_safe(2s);
  expect_whole_points_on_disk();
  EXPECT_LT(points_by_sensor(measurements()).size(), static_cast<std::size_t>(kOrientations * kPoints))
      << "the unplug did not land before the campaign's end";

  sim::SimSerialFaults replug;
  replug.unplugged = false;
  control->set_sensor_faults("boom", replug);
  resume_and_check();
}

TEST_F(TwoSensorProcessFaults, AnOptionalSensorUnpluggedMidSweepIsLeftOutAndTheCampaignCompletes) {
  row_file = "two_sensors_optional_unplugged__mid_sweep";
  row = "| two_sensors_optional_unplugged | mid-sweep (after the 3rd point) | the second sensor (`boom`, "
        "`optional: true`) unplugged and left so | recovered without it: left out, warned | done; every point of "
        "adcs, boom's until the unplug, sensors.json says boom was left out | - | ";
  write_procedure("{adcs: {}, boom: {optional: true}}");
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_points(*run, 3)) << run->output();
  sim::SimSerialFaults unplug;
  unplug.unplugged = true;
  control->set_sensor_faults("boom", unplug);
  const ExitStatus st = run->wait(120s);
  EXPECT_FALSE(run->timed_out()) << run->output();
  EXPECT_EQ(st.code, 0) << run->output();
  expect_supply_safe(2s);
  expect_complete_rows(run_dir / "measurements.csv");

  // adcs: every point once, whole. boom: whole points, a prefix of the campaign in file order
  // (nothing of it after the first point it missed), and not all of them.
  const std::vector<runfolder::MeasurementRow> rows = measurements();
  const auto points = points_by_sensor(rows);
  EXPECT_EQ(points.size(), static_cast<std::size_t>(kOrientations * kPoints));
  std::set<PointKey> boom_points;
  bool boom_gone = false;
  PointKey previous{"", -1};
  for (const auto& r : rows) {
    const PointKey key{r.orientation, r.point};
    if (key == previous) continue;
    previous = key;
    const auto& by_sensor = points.at(key);
    const bool has_boom = by_sensor.count("boom") > 0;
    if (!has_boom) boom_gone = true;
    EXPECT_FALSE(has_boom && boom_gone) << "boom's rows at " << key.first << " point " << key.second
                                        << " after a point it missed";
    if (has_boom) boom_points.insert(key);
  }
  for (const auto& entry : points) {
    const auto& by_sensor = entry.second;
    EXPECT_EQ(by_sensor.count("adcs") ? by_sensor.at("adcs").size() : 0u, static_cast<std::size_t>(kSamplesPerPoint))
        << "adcs at " << entry.first.first << " point " << entry.first.second;
    if (by_sensor.count("boom")) {
      EXPECT_EQ(by_sensor.at("boom").size(), static_cast<std::size_t>(kSamplesPerPoint))
          << "boom at " << entry.first.first << " point " << entry.first.second;
    }
  }
  EXPECT_GE(boom_points.size(), 3u) << "boom's points before the unplug were lost";
  EXPECT_LT(boom_points.size(), static_cast<std::size_t>(kOrientations * kPoints)) << "boom was never left out";

  runfolder::SensorsFile sensors;
  ASSERT_NO_THROW(sensors = nlohmann::json::parse(read_text(run_dir / runfolder::SensorsFile::kFileName))
                                .get<runfolder::SensorsFile>());
  ASSERT_EQ(sensors.sensors.size(), 2u);
  EXPECT_EQ(sensors.sensors[0].name, "adcs");
  EXPECT_EQ(sensors.sensors[0].left_out, "");
  EXPECT_EQ(sensors.sensors[1].name, "boom");
  EXPECT_NE(sensors.sensors[1].left_out, "") << "sensors.json does not say boom was left out";

  const std::string log = read_text(run_dir / "campaign.log");
  EXPECT_NE(log.find("sensor boom failed at sweep"), std::string::npos) << log;
  EXPECT_NE(log.find("it is optional: the campaign goes on without it"), std::string::npos) << log;
}

}  // namespace two_sensor_process_faults

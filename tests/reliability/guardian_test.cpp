// The guardian and the lab lock, with whole processes: a `helmcal run` subprocess drives a
// `helmcal simulate` subprocess whose supply has its device watchdog off (timeout 0), as a lab of
// Riden RD6006 units has none. SIGKILL of the run mid-sweep and mid-ramp: its guardian (`helmcal
// guard`) must bring every setpoint to zero and every output off within 2 s, read from the
// device by Debian's mbpoll, and `--resume` then completes the campaign with every point once.
// Against the lab with polarity relays (config/simulated-relays.yaml) too, and SIGKILL during a
// polarity flip there: the simulator counts no relay switched under current.
// The guardian survives SIGHUP and SIGINT, and SIGTERM makes it act before it ends. A second command on the same lab is refused (exit 1,
// naming the holder) while the campaign goes on unaffected.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>

#include "hardware/sim/sim_control_client.hpp"
#include "support/eventually.hpp"
#include "support/shell.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/reliability/campaign_rig.hpp"
#include "tests/reliability/simulator_process.hpp"
#include "tests/support/csv_rows.hpp"

namespace {


using namespace helmcal;
using namespace helmcal::reliability;
using namespace helmcal::test_support;
namespace fs = std::filesystem;

constexpr int kGuardianPoints = 12;
constexpr auto kGuardianSafeWithin = 2s;  // the guardian's promise: no current for more than 2 s

// The two shipped simulated labs: the bipolar supply, and unipolar channels with polarity relays.
enum class Lab { bipolar, relays };

// The shipped simulated lab, made fast, with the supply's device watchdog off.
void write_unwatched_sim_config(const fs::path& path, double slew_a_per_s, Lab lab) {
  const bool relays = lab == Lab::relays;
  YAML::Node doc = relays ? fast_sim_config("simulated-relays.yaml", "simulated-supply-relays.yaml")
                          : fast_sim_config("simulated.yaml", "simulated-supply.yaml");
  doc["supply"]["watchdog"]["table"] = "holding";
  doc["supply"]["watchdog"]["address"] = 4;
  doc["supply"]["watchdog"]["timeout_ms"] = 0;  // the device would keep its current forever
  doc["supply"]["watchdog"]["ms_per_count"] = 1;
  doc["supply"]["limits"]["max_slew_a_per_s"] = slew_a_per_s;
  doc["supply"]["link"]["response_timeout_ms"] = 500;
  doc["simulation"]["supply"]["slew_a_per_s"] = 2000;
  write_yaml(path, doc);
}

using test_support::csv_data_rows;

bool alive(pid_t pid) { return pid > 0 && ::kill(pid, 0) == 0; }

class Guardian : public ::testing::Test {
 protected:
  void start_simulator(double slew_a_per_s, Lab lab = Lab::bipolar) {
    // This test's own runtime folder: its locks meet no other test's.
    ::setenv("HELMCAL_RUNTIME_DIR", (dir.path() / "locks").c_str(), 1);
    write_unwatched_sim_config(dir.path() / "sim.yaml", slew_a_per_s, lab);
    std::ofstream(dir.path() / "procedure.yaml") << campaign_procedure_text({"guardian", kGuardianPoints, 0.02, 0.5});
    nlohmann::json endpoints;
    ASSERT_NO_FATAL_FAILURE(start_simulate_process(dir.path(), dir.path() / "sim.yaml", simulator, endpoints));
    control = std::make_unique<sim::SimControlClient>(endpoints.at("control").get<std::string>());
    modbus_port = YAML::LoadFile((dir.path() / "lab.yaml").string())["supply"]["link"]["port"].as<int>();
  }
  void TearDown() override {
    if (!row.empty()) {
      fs::create_directories("fault_matrix");
      std::ofstream("fault_matrix/" + row_file + ".md") << row << (HasFailure() ? "FAIL" : "pass") << " |\n";
    }
    if (simulator) {
      simulator->signal(SIGINT);
      simulator->wait(10s);
    }
    ::unsetenv("HELMCAL_RUNTIME_DIR");  // the next test in this process must not inherit a removed folder
  }

  std::unique_ptr<BackgroundProcess> start(const std::vector<std::string>& args, const std::string& log) {
    std::vector<std::string> argv{HELMCAL_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    return std::make_unique<BackgroundProcess>(argv, dir.path(), dir.path() / log);
  }
  std::unique_ptr<BackgroundProcess> start_run(const std::vector<std::string>& extra) {
    std::vector<std::string> args{"run", (dir.path() / "procedure.yaml").string(), "--config",
                                  (dir.path() / "lab.yaml").string(), "--yes"};
    args.insert(args.end(), extra.begin(), extra.end());
    return start(args, "run-" + std::to_string(++runs) + ".log");
  }
  bool wait_for_rows(const BackgroundProcess& run, long rows) {
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < deadline && !run.exited()) {
      if (csv_data_rows(run_dir / "measurements.csv") >= rows) return true;
      std::this_thread::sleep_for(2ms);
    }
    return false;
  }
  // The guardian's pid, from its first line in guardian.log ("... guard[1234] guarding ...").
  pid_t guardian_pid() {
    pid_t pid = -1;
    helmcal::testing::eventually(
        [&] {
          std::smatch m;
          const std::string log = fs::exists(run_dir / "guardian.log") ? read_text(run_dir / "guardian.log") : "";
          if (std::regex_search(log, m, std::regex(R"(guard\[(\d+)\])"))) pid = std::stoi(m[1]);
          return pid > 0;
        },
        10s);
    return pid;
  }

  // Holding 0-3 of the simulated supply (x, y, z setpoint counts; output enable), read by a
  // third-party client, so that nothing of helmcal stands between the device and the assertion.
  std::array<int, 4> mbpoll_holding() {
    std::array<int, 4> v{-1, -1, -1, -1};
    const test_support::RunResult shell = test_support::run_shell(
        fmt::format("timeout 10 mbpoll -m tcp -a 1 -0 -1 -o 1 -p {} -t 4 -r 0 -c 4 127.0.0.1", modbus_port));
    const std::string& out = shell.output;
    for (int i = 0; i < 4; ++i) {
      std::smatch m;
      if (std::regex_search(out, m, std::regex("\\[" + std::to_string(i) + "\\]:\\s*(-?\\d+)"))) v[i] = std::stoi(m[1]);
    }
    EXPECT_EQ(shell.exit_code, 0) << out;
    return v;
  }

  // Within kGuardianSafeWithin of `since` (a bounded wait, the guardian's promise, not a benchmark): the
  // device itself drives nothing, and mbpoll reads every setpoint zero and the outputs off.
  void expect_safe_within_2s(std::chrono::steady_clock::time_point since) {
    sim::SimSupplyState s = control->supply_state();
    while ((s.outputs_on || s.output_a.cwiseAbs().maxCoeff() > 1e-3 || s.setpoint_a.cwiseAbs().maxCoeff() > 0) &&
           std::chrono::steady_clock::now() < since + kGuardianSafeWithin) {
      std::this_thread::sleep_for(5ms);
      s = control->supply_state();
    }
    const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
    EXPECT_FALSE(s.outputs_on) << "after " << took_s << " s";
    EXPECT_LT(s.output_a.cwiseAbs().maxCoeff(), 1e-3) << s.output_a.transpose();
    std::cout << "[ figure   ] coils safe " << took_s << " s after the kill\n";  // for docs/reliability.md
    const auto regs = mbpoll_holding();
    EXPECT_EQ(regs, (std::array<int, 4>{0, 0, 0, 0})) << "mbpoll: x, y, z setpoint counts, output enable";
  }

  // Its record is complete only once it has ended: "made safe" reaches guardian.log a moment
  // before the journal record (CI once read the journal in between).
  void expect_guardian_ended_with_its_record(pid_t guard) {
    ASSERT_TRUE(helmcal::testing::eventually([&] { return !alive(guard); }, 10s)) << "the guardian did not end";
    const std::string log = read_text(run_dir / "guardian.log");
    EXPECT_NE(log.find("ended without a clean exit"), std::string::npos) << log;
    EXPECT_NE(log.find("made safe"), std::string::npos) << log;
    EXPECT_NE(read_text(run_dir / "journal.jsonl").find("\"event\":\"guardian\""), std::string::npos);
  }

  void resume_and_check() {
    auto resumed = start_run({"--resume", run_dir.string()});
    const ExitStatus st = resumed->wait(120s);
    EXPECT_EQ(st.code, 0) << resumed->output();
    expect_every_point_once();
  }

  void expect_every_point_once() {
    expect_complete_rows(run_dir / "measurements.csv");
    std::vector<runfolder::MeasurementRow> rows;
    ASSERT_NO_THROW(rows = runfolder::read_measurements((run_dir / "measurements.csv").string()));
    std::map<std::pair<std::string, long>, std::set<int>> seen;
    for (const auto& r : rows)
      EXPECT_TRUE((seen[{r.orientation, r.point}].insert(r.sample).second)) << r.orientation << " " << r.point;
    EXPECT_EQ(seen.size(), static_cast<std::size_t>(2 * kGuardianPoints));
    EXPECT_EQ(rows.size(), static_cast<std::size_t>(2 * kGuardianPoints * kSamplesPerPoint));
  }

  // No relay switched with current flowing, by the simulator's own count (a bipolar lab has none).
  void expect_no_relay_switched_under_current(Lab lab) {
    const auto r = control->relay_state();
    EXPECT_EQ(r.present, lab == Lab::relays);
    EXPECT_EQ(r.under_current, 0) << r.switches << " switches";
    if (lab == Lab::relays) std::cout << "[ figure   ] relay switches " << r.switches << ", under current " << r.under_current << "\n";
  }

  void sigkill_mid_sweep(Lab lab) {
    start_simulator(500, lab);
    auto run = start_run({"--out", run_dir.string()});
    ASSERT_TRUE(wait_for_rows(*run, 3 * kSamplesPerPoint)) << run->output();
    const pid_t guard = guardian_pid();
    ASSERT_TRUE(alive(guard));
    EXPECT_TRUE(control->supply_state().outputs_on) << "the kill did not land mid-sweep";
    run->signal(SIGKILL);
    const auto killed_at = std::chrono::steady_clock::now();
    EXPECT_EQ(run->wait(5s).signal, SIGKILL);
    expect_safe_within_2s(killed_at);
    expect_guardian_ended_with_its_record(guard);
    expect_complete_rows(run_dir / "measurements.csv");
    resume_and_check();
    expect_no_relay_switched_under_current(lab);
  }

  void sigkill_mid_ramp(Lab lab) {
    start_simulator(20, lab);  // the driver's slew limit: a ramp takes tens of ms, steps every 20 ms
    auto run = start_run({"--out", run_dir.string()});
    ASSERT_TRUE(wait_for_rows(*run, 3 * kSamplesPerPoint)) << run->output();
    const pid_t guard = guardian_pid();
    // Mid-ramp: two readings of the device's setpoint a moment apart differ.
    bool ramping = false;
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    Eigen::Vector3d last = control->supply_state().setpoint_a;
    while (!ramping && std::chrono::steady_clock::now() < deadline && !run->exited()) {
      const Eigen::Vector3d now = control->supply_state().setpoint_a;
      ramping = (now - last).cwiseAbs().maxCoeff() > 1e-4 && now.cwiseAbs().maxCoeff() > 0.05;
      last = now;
    }
    ASSERT_TRUE(ramping) << "no ramp seen";
    run->signal(SIGKILL);
    const auto killed_at = std::chrono::steady_clock::now();
    EXPECT_EQ(run->wait(5s).signal, SIGKILL);
    expect_safe_within_2s(killed_at);
    expect_guardian_ended_with_its_record(guard);
    resume_and_check();
    expect_no_relay_switched_under_current(lab);
  }

  TempDir dir{"guardian"};
  fs::path run_dir = dir.path() / "run";
  std::unique_ptr<BackgroundProcess> simulator;
  std::unique_ptr<sim::SimControlClient> control;
  int modbus_port = 0;
  int runs = 0;
  std::string row_file;
  std::string row;
};

TEST_F(Guardian, SigkillMidSweepTheGuardianZeroesTheCoilsWithin2s) {
  row_file = "sigkill_no_watchdog__mid_sweep";
  row = "| sigkill_no_watchdog | mid-sweep (3rd point) | SIGKILL of `helmcal run`, device watchdog off | "
        "stopped; the guardian ramps to zero, outputs off within 2 s (mbpoll) | killed; guardian made safe | "
        "`helmcal run --resume`, every point once | ";
  sigkill_mid_sweep(Lab::bipolar);
}

TEST_F(Guardian, SigkillMidRampTheGuardianRampsDownFromWhatTheDeviceDrives) {
  row_file = "sigkill_no_watchdog__mid_ramp";
  row = "| sigkill_no_watchdog | ramp (setpoint moving) | SIGKILL of `helmcal run` while it ramps, device watchdog "
        "off | stopped; the guardian ramps to zero, outputs off within 2 s (mbpoll) | killed; guardian made safe | "
        "`helmcal run --resume`, every point once | ";
  sigkill_mid_ramp(Lab::bipolar);
}

// The same two against unipolar channels with polarity relays (config/simulated-relays.yaml): the
// guardian ramps each magnitude down and never touches a relay; the simulator counts none
// switched under current, by the guardian or by the resumed run's activation.
TEST_F(Guardian, RelayLabSigkillMidSweepTheGuardianZeroesTheCoilsWithin2s) {
  row_file = "sigkill_no_watchdog_relays__mid_sweep";
  row = "| sigkill_no_watchdog_relays | mid-sweep (3rd point) | SIGKILL of `helmcal run`, device watchdog off, "
        "unipolar channels with polarity relays | stopped; the guardian ramps to zero, outputs off within 2 s "
        "(mbpoll); no relay switched under current | killed; guardian made safe | `helmcal run --resume`, every "
        "point once | ";
  sigkill_mid_sweep(Lab::relays);
}

TEST_F(Guardian, RelayLabSigkillMidRampTheGuardianRampsDownFromWhatTheDeviceDrives) {
  row_file = "sigkill_no_watchdog_relays__mid_ramp";
  row = "| sigkill_no_watchdog_relays | ramp (setpoint moving) | SIGKILL of `helmcal run` while it ramps, device "
        "watchdog off, polarity relays | stopped; the guardian ramps to zero, outputs off within 2 s (mbpoll); no "
        "relay switched under current | killed; guardian made safe | `helmcal run --resume`, every point once | ";
  sigkill_mid_ramp(Lab::relays);
}

// SIGKILL during a polarity flip: the moment is the simulator's relay log showing a relay switch
// in the sweep (the driver has ramped every channel sharing the output enable to zero, turned the
// outputs off and switched the relay; it is about to turn them on and ramp to the new point). The
// kill lands before that point is recorded. The guardian then ramps down from whatever the
// device drives, with the relay reversed, and leaves the relays alone.
TEST_F(Guardian, RelayLabSigkillDuringAPolarityFlipSwitchesNoRelayUnderCurrent) {
  row_file = "sigkill_no_watchdog_relays__polarity_flip";
  row = "| sigkill_no_watchdog_relays | polarity flip (relay just switched, point not yet recorded) | SIGKILL of "
        "`helmcal run` during a flip, device watchdog off, polarity relays | stopped; the guardian ramps to zero, "
        "outputs off within 2 s (mbpoll); no relay switched under current | killed; guardian made safe | "
        "`helmcal run --resume`, every point once | ";
  start_simulator(20, Lab::relays);  // the ramp after the switch takes tens of ms: the kill lands in it
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_rows(*run, 3 * kSamplesPerPoint)) << run->output();
  const pid_t guard = guardian_pid();
  ASSERT_TRUE(alive(guard));
  const int switches_before = control->relay_state().switches;
  long rows_at_switch = -1;
  sim::SimRelayState at_switch;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline && !run->exited()) {
    const long rows = csv_data_rows(run_dir / "measurements.csv");
    at_switch = control->relay_state();
    if (at_switch.switches > switches_before) {
      rows_at_switch = rows;
      break;
    }
  }
  ASSERT_GE(rows_at_switch, 0) << "no polarity flip seen in the sweep\n" << run->output();
  run->signal(SIGKILL);
  const auto killed_at = std::chrono::steady_clock::now();
  EXPECT_EQ(run->wait(5s).signal, SIGKILL);
  EXPECT_EQ(csv_data_rows(run_dir / "measurements.csv"), rows_at_switch)
      << "the point after the flip was recorded before the kill: the kill did not land in the flip";
  EXPECT_GT(at_switch.switches, switches_before);
  expect_safe_within_2s(killed_at);
  expect_guardian_ended_with_its_record(guard);
  {
    std::smatch m;  // what the guardian found, for docs/reliability.md
    const std::string log = read_text(run_dir / "guardian.log");
    if (std::regex_search(log, m, std::regex("connected to [^\n]*"))) std::cout << "[ figure   ] guardian " << m[0] << "\n";
    std::cout << "[ figure   ] relays at the kill " << at_switch.reversed[0] << at_switch.reversed[1]
              << at_switch.reversed[2] << " (x y z, 1 = reversed)\n";
  }
  EXPECT_EQ(control->relay_state().switches, at_switch.switches) << "the guardian switched a relay";
  EXPECT_EQ(control->relay_state().under_current, 0) << "a relay was switched under current";
  resume_and_check();
}

TEST_F(Guardian, SurvivesSighupAndSigintThenStillActs) {
  row_file = "guardian_sighup";
  row = "| guardian_sighup | mid-sweep | SIGHUP and SIGINT to the guardian (a closed terminal), then SIGKILL of "
        "`helmcal run` | the guardian ignores both, then makes the coils safe within 2 s | guardian alive; made safe | "
        "`helmcal run --resume`, every point once | ";
  start_simulator(500);
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_rows(*run, 3 * kSamplesPerPoint)) << run->output();
  const pid_t guard = guardian_pid();
  ASSERT_TRUE(alive(guard));
  ::kill(guard, SIGHUP);
  ::kill(guard, SIGINT);
  std::this_thread::sleep_for(200ms);
  EXPECT_TRUE(alive(guard)) << "SIGHUP or SIGINT ended the guardian";
  run->signal(SIGKILL);
  const auto killed_at = std::chrono::steady_clock::now();
  run->wait(5s);
  expect_safe_within_2s(killed_at);
  expect_guardian_ended_with_its_record(guard);
  resume_and_check();
}

TEST_F(Guardian, SigtermMakesTheCoilsSafeBeforeItEnds) {
  start_simulator(500);
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_rows(*run, 3 * kSamplesPerPoint)) << run->output();
  const pid_t guard = guardian_pid();
  ASSERT_TRUE(alive(guard));
  ::kill(guard, SIGTERM);
  ASSERT_TRUE(helmcal::testing::eventually([&] { return !alive(guard); }, 10s)) << "SIGTERM did not end it";
  const std::string log = read_text(run_dir / "guardian.log");
  EXPECT_NE(log.find("SIGTERM: making the coils safe"), std::string::npos) << log;
  EXPECT_NE(log.find("made safe"), std::string::npos) << log;
  // The campaign lost its outputs under it: it stops (safely, by its own checks), it does not hang.
  run->wait(60s);
  EXPECT_FALSE(run->timed_out()) << run->output();
  EXPECT_FALSE(control->supply_state().outputs_on);
}

TEST_F(Guardian, ACleanRunEndsItsGuardianAndReleasesTheLab) {
  start_simulator(500);
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_rows(*run, 1)) << run->output();
  const pid_t guard = guardian_pid();
  EXPECT_EQ(run->wait(120s).code, 0) << run->output();
  EXPECT_FALSE(alive(guard)) << "the guardian outlived a clean run";
  const std::string log = read_text(run_dir / "guardian.log");
  EXPECT_NE(log.find("ended cleanly"), std::string::npos) << log;
  EXPECT_EQ(log.find("making the coils safe"), std::string::npos) << log;
  // The lab is free again, and its lock files are gone.
  auto field = start({"field", "1", "2", "3", "--config", (dir.path() / "lab.yaml").string(), "--hold-s", "0"},
                     "field.log");
  EXPECT_EQ(field->wait(30s).code, 0) << field->output();
  for (const auto& e : fs::directory_iterator(dir.path() / "locks"))
    EXPECT_NE(e.path().extension(), ".lock") << e.path() << " left behind";
}

TEST_F(Guardian, ASecondCommandIsRefusedWhileACampaignRunsAndTheCampaignGoesOn) {
  row_file = "second_command";
  row = "| second_command | mid-sweep | `helmcal check` and `helmcal field` on the same lab while `helmcal run` "
        "runs | refused, exit 1, naming pid, command and run folder | done, unaffected | every point once | ";
  start_simulator(500);
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_rows(*run, 2 * kSamplesPerPoint)) << run->output();
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"check", "--config", (dir.path() / "lab.yaml").string()},
           {"field", "1", "2", "3", "--config", (dir.path() / "lab.yaml").string(), "--hold-s", "0"}}) {
    auto second = start(args, args[0] + ".log");
    const ExitStatus st = second->wait(30s);
    const std::string out = second->output();
    EXPECT_EQ(st.code, 1) << out;
    EXPECT_NE(out.find("in use"), std::string::npos) << out;
    EXPECT_NE(out.find("pid " + std::to_string(run->pid())), std::string::npos) << out;
    EXPECT_NE(out.find("helmcal run"), std::string::npos) << out;
    EXPECT_NE(out.find(run_dir.string()), std::string::npos) << out;
  }
  EXPECT_EQ(run->wait(120s).code, 0) << run->output();
  expect_every_point_once();
}

}  // namespace

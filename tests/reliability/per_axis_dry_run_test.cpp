// The Riden lab as an operator runs it, in whole processes: `helmcal simulate` serves three
// simulated RD6006 and a relay board, each on its own Modbus RTU pseudo-terminal
// (config/simulated-riden.yaml), and `helmcal run` drives them through the config it wrote
// (presets/riden-rd6006.yaml: links x, y, z and relay, paced at 8 requests per second per unit,
// the model id checked, no device watchdog, so the guardian watches). A whole campaign completes
// through the four links; SIGKILL of it mid-sweep leaves the guardian to bring each unit to zero
// over its own link, read back by Debian's mbpoll in RTU mode on each unit's port.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>

#include "hardware/sim/sim_control_client.hpp"
#include "support/eventually.hpp"
#include "support/shell.hpp"
#include "tests/reliability/campaign_rig.hpp"
#include "tests/reliability/simulator_process.hpp"
#include "tests/support/csv_rows.hpp"

namespace {


using namespace helmcal;
using namespace helmcal::reliability;
using namespace helmcal::test_support;
namespace fs = std::filesystem;

constexpr int kDryRunPoints = 5;

using test_support::csv_data_rows;

class PerAxisDryRun : public ::testing::Test {
 protected:
  void SetUp() override {
    ::setenv("HELMCAL_RUNTIME_DIR", (dir.path() / "locks").c_str(), 1);  // this test's own locks
    write_yaml(dir.path() / "sim.yaml", fast_sim_config("simulated-riden.yaml", "riden-rd6006.yaml"));
    std::ofstream(dir.path() / "procedure.yaml") << campaign_procedure_text({"per-axis", kDryRunPoints, 0.02, 2.0});
    nlohmann::json endpoints;
    ASSERT_NO_FATAL_FAILURE(start_simulate_process(dir.path(), dir.path() / "sim.yaml", simulator, endpoints));
    links = endpoints.at("modbus_links").get<std::map<std::string, std::string>>();
    control = std::make_unique<sim::SimControlClient>(endpoints.at("control").get<std::string>());
  }
  void TearDown() override {
    if (!row.empty()) {  // this case's row of the fault matrix (scripts/fault-matrix.sh)
      fs::create_directories("fault_matrix");
      std::ofstream("fault_matrix/sigkill_no_watchdog_per_axis__mid_sweep.md") << row << (HasFailure() ? "FAIL" : "pass") << " |\n";
    }
    if (simulator) {
      simulator->signal(SIGINT);
      simulator->wait(10s);
    }
    ::unsetenv("HELMCAL_RUNTIME_DIR");
  }

  // A new campaign into run_dir, or with `--resume run_dir` the one there continued.
  std::unique_ptr<BackgroundProcess> start_run(const std::vector<std::string>& extra = {"--out"}) {
    std::vector<std::string> argv{HELMCAL_BINARY, "run", (dir.path() / "procedure.yaml").string(), "--config",
                                  (dir.path() / "lab.yaml").string(), "--yes"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    argv.push_back(run_dir.string());
    return std::make_unique<BackgroundProcess>(argv, dir.path(), dir.path() / ("run-" + std::to_string(++runs) + ".log"));
  }

  void expect_every_unit_at_zero_by_mbpoll() {
    for (const char* link : {"x", "y", "z"}) {
      EXPECT_EQ(riden_iset_and_output(links.at(link)), (std::pair<int, int>{0, 0})) << "unit " << link << ": I-SET, output";
    }
  }

  TempDir dir{"per-axis-dry-run"};
  fs::path run_dir = dir.path() / "run";
  std::unique_ptr<BackgroundProcess> simulator;
  std::unique_ptr<sim::SimControlClient> control;
  std::map<std::string, std::string> links;
  int runs = 0;
  std::string row;
};

TEST_F(PerAxisDryRun, ACampaignRunsThroughFourRtuLinksAsTwoProcesses) {
  ASSERT_EQ(links.size(), 4u);
  auto run = start_run();
  const ExitStatus st = run->wait(180s);
  ASSERT_EQ(st.code, 0) << run->output();
  const std::string log = run->output();
  for (const char* link : {"x", "y", "z", "relay"}) {
    EXPECT_NE(log.find(std::string(link) + ": Modbus RTU " + links.at(link)), std::string::npos) << link << "\n" << log;
  }
  EXPECT_NE(log.find("guardian started"), std::string::npos) << "a Riden has no watchdog: the guardian watches\n" << log;
  expect_complete_rows(run_dir / "measurements.csv");
  expect_every_point_once(run_dir / "measurements.csv", 2);
  const auto relays = control->relay_state();
  EXPECT_GT(relays.switches, 0) << "the campaign reversed coils";
  EXPECT_EQ(relays.under_current, 0);
  expect_every_unit_at_zero_by_mbpoll();
}

TEST_F(PerAxisDryRun, SigkillMidSweepTheGuardianZeroesEveryUnitOverItsOwnLink) {
  row = "| sigkill_no_watchdog_per_axis | mid-sweep (3rd point) | SIGKILL of `helmcal run` against three RD6006 and a relay "
        "board, each on its own RTU link, 8 requests/s per unit | stopped; the guardian brings every unit to zero over "
        "its own link (mbpoll on each port); no relay switched under current | killed; guardian made safe | "
        "`helmcal run --resume`, every point once | ";
  auto run = start_run();
  ASSERT_TRUE(helmcal::testing::eventually([&] { return csv_data_rows(run_dir / "measurements.csv") >= 2 * kSamplesPerPoint; },
                                           120s))
      << run->output();
  EXPECT_TRUE(control->supply_state().outputs_on) << "the kill did not land mid-sweep";
  run->signal(SIGKILL);
  const auto killed_at = std::chrono::steady_clock::now();
  EXPECT_EQ(run->wait(5s).signal, SIGKILL);
  // A bounded wait (no benchmark): every unit, each over its own link, at zero with its output off.
  sim::SimSupplyState s = control->supply_state();
  while ((s.outputs_on || s.output_a.cwiseAbs().maxCoeff() > 1e-3) && std::chrono::steady_clock::now() < killed_at + 10s) {
    std::this_thread::sleep_for(10ms);
    s = control->supply_state();
  }
  std::cout << "[ figure   ] every unit safe "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count()
            << " s after the kill\n";  // for docs/reliability.md
  EXPECT_FALSE(s.outputs_on);
  EXPECT_LT(s.output_a.cwiseAbs().maxCoeff(), 1e-3) << s.output_a.transpose();
  ASSERT_TRUE(helmcal::testing::eventually(
      [&] { return fs::exists(run_dir / "guardian.log") && read_text(run_dir / "guardian.log").find("made safe") != std::string::npos; },
      20s))
      << (fs::exists(run_dir / "guardian.log") ? read_text(run_dir / "guardian.log") : "no guardian.log");
  // Once the guardian has ended it holds no port: mbpoll can open each one.
  std::smatch m;
  const std::string guard_log = read_text(run_dir / "guardian.log");
  ASSERT_TRUE(std::regex_search(guard_log, m, std::regex(R"(guard\[(\d+)\])"))) << guard_log;
  const pid_t guard = std::stoi(m[1]);
  ASSERT_TRUE(helmcal::testing::eventually([&] { return ::kill(guard, 0) != 0; }, 10s)) << "the guardian did not end";
  expect_every_unit_at_zero_by_mbpoll();
  EXPECT_EQ(control->relay_state().under_current, 0);
  auto resumed = start_run({"--resume"});
  EXPECT_EQ(resumed->wait(180s).code, 0) << resumed->output();
  expect_every_point_once(run_dir / "measurements.csv", 2);
}

}  // namespace

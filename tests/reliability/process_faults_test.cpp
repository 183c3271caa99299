// Faults that need whole processes: a `helmcal run` subprocess drives a `helmcal simulate`
// subprocess through the config the simulator writes, exactly as an operator's second terminal
// would. SIGKILL mid-point leaves nothing to clean up: the supply's device watchdog must turn the
// outputs off by itself; SIGINT (with no operator at stdin to answer) aborts safely. In both
// cases measurements.csv holds only complete rows and `helmcal run --resume` completes the
// campaign with every point exactly once.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "hardware/sim/sim_control_client.hpp"
#include "support/eventually.hpp"
#include "tests/reliability/campaign_rig.hpp"
#include "tests/reliability/simulator_process.hpp"
#include "tests/support/csv_rows.hpp"

namespace {

using namespace helmcal;
using namespace helmcal::reliability;
using namespace helmcal::test_support;
namespace fs = std::filesystem;

constexpr int kWatchdogMs = 300;

// The shipped simulated lab, made fast, with the supply's watchdog at kWatchdogMs.
void write_fast_sim_config(const fs::path& path) {
  YAML::Node doc = fast_sim_config("simulated.yaml", "simulated-supply.yaml");
  doc["supply"]["watchdog"]["table"] = "holding";
  doc["supply"]["watchdog"]["address"] = 4;
  doc["supply"]["watchdog"]["timeout_ms"] = kWatchdogMs;
  doc["supply"]["watchdog"]["ms_per_count"] = 1;
  doc["supply"]["limits"]["max_slew_a_per_s"] = 500;
  doc["supply"]["link"]["response_timeout_ms"] = 500;
  doc["simulation"]["supply"]["slew_a_per_s"] = 2000;
  write_yaml(path, doc);
}

std::string procedure_text(int points) {
  return campaign_procedure_text({"process-faults", points, 0.02, 0.5});
}

using test_support::csv_data_rows;

class ProcessFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    write_fast_sim_config(dir.path() / "sim.yaml");
    std::ofstream(dir.path() / "procedure.yaml") << procedure_text(kPoints);
    nlohmann::json endpoints;
    ASSERT_NO_FATAL_FAILURE(start_simulate_process(dir.path(), dir.path() / "sim.yaml", simulator, endpoints));
    control = std::make_unique<sim::SimControlClient>(endpoints.at("control").get<std::string>());
  }
  void TearDown() override {
    if (!row.empty()) {
      std::filesystem::create_directories("fault_matrix");
      std::ofstream("fault_matrix/" + row_file + ".md") << row << (HasFailure() ? "FAIL" : "pass") << " |\n";
    }
    if (simulator) {
      simulator->signal(SIGINT);
      simulator->wait(10s);
    }
  }

  std::unique_ptr<BackgroundProcess> start_run(const std::vector<std::string>& extra) {
    std::vector<std::string> args{HELMCAL_BINARY, "run", (dir.path() / "procedure.yaml").string(), "--config",
                                  (dir.path() / "lab.yaml").string(), "--yes"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<BackgroundProcess>(args, dir.path(), dir.path() / ("run-" + std::to_string(++runs) + ".log"));
  }

  // Waits until the campaign has written at least `rows` data rows.
  bool wait_for_rows(const BackgroundProcess& run, long rows) {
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

  // `folder_alone`: `helmcal run --resume DIR` only, the procedure and the config from the run's copies.
  void resume_and_check(bool folder_alone = false) {
    auto resumed = folder_alone ? std::make_unique<BackgroundProcess>(
                                      std::vector<std::string>{HELMCAL_BINARY, "run", "--yes", "--resume", run_dir.string()},
                                      dir.path(), dir.path() / ("run-" + std::to_string(++runs) + ".log"))
                                : start_run({"--resume", run_dir.string()});
    const ExitStatus st = resumed->wait(120s);
    EXPECT_EQ(st.code, 0) << resumed->output();
    // The prediction is the whole campaign's, and a resume says so beside its shorter actual time.
    EXPECT_NE(resumed->output().find("that is the whole campaign, and a resume measures only what is not on disk"),
              std::string::npos)
        << resumed->output();
    expect_supply_safe(2s);
    expect_complete_rows(run_dir / "measurements.csv");
    std::vector<runfolder::MeasurementRow> rows;
    ASSERT_NO_THROW(rows = runfolder::read_measurements((run_dir / "measurements.csv").string()));
    std::map<std::pair<std::string, long>, std::set<int>> seen;
    for (const auto& r : rows)
      EXPECT_TRUE((seen[{r.orientation, r.point}].insert(r.sample).second)) << r.orientation << " " << r.point;
    EXPECT_EQ(seen.size(), static_cast<std::size_t>(2 * kPoints));
    EXPECT_EQ(rows.size(), static_cast<std::size_t>(2 * kPoints * kSamplesPerPoint));
  }

  static constexpr int kPoints = 12;
  TempDir dir{"process"};
  fs::path run_dir = dir.path() / "run";
  std::unique_ptr<BackgroundProcess> simulator;
  std::unique_ptr<sim::SimControlClient> control;
  sim::SimSupplyState last_state;
  int runs = 0;
  std::string row_file;  // this case's row of the fault-matrix table (scripts/fault-matrix.sh)
  std::string row;
};

TEST_F(ProcessFaults, SigkillMidPointTheWatchdogTurnsTheOutputsOff) {
  row_file = "sigkill__mid_point";
  row = "| sigkill | mid-point (3rd point of the first sweep) | SIGKILL of the `helmcal run` process | "
        "stopped; the device watchdog (300 ms) turns the outputs off | killed; watchdog bit set, outputs off | "
        "`helmcal run --resume`, every point once | ";
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_rows(*run, 3 * kSamplesPerPoint)) << run->output();
  // Mid-sweep: the outputs are on and current flows; nothing of the run process survives this.
  const sim::SimSupplyState before = control->supply_state();
  run->signal(SIGKILL);
  const ExitStatus st = run->wait(5s);
  EXPECT_EQ(st.signal, SIGKILL);
  EXPECT_TRUE(before.outputs_on) << "the kill did not land mid-sweep";
  // The device watchdog (kWatchdogMs without a request) must bring the coils to zero.
  expect_supply_safe(std::chrono::milliseconds(kWatchdogMs * 3 + 1000));
  EXPECT_TRUE(last_state.status_bits & (1u << 3)) << "watchdog-expired bit not set: status " << last_state.status_bits;
  expect_complete_rows(run_dir / "measurements.csv");
  resume_and_check();
}

TEST_F(ProcessFaults, SigintMidSweepWithNoOperatorAbortsSafely) {
  row_file = "sigint__mid_sweep";
  row = "| sigint_once_no_operator | mid-sweep (3rd point) | SIGINT to `helmcal run`, stdin at end of file | "
        "stopped safely (pause, no answer, abort) | aborted by the engine, outputs off | "
        "`helmcal run --resume`, every point once | ";
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_rows(*run, 3 * kSamplesPerPoint)) << run->output();
  run->signal(SIGINT);  // pause at the next safe point; stdin is /dev/null: no one answers, abort
  const ExitStatus st = run->wait(30s);
  EXPECT_FALSE(run->timed_out()) << run->output();
  EXPECT_NE(st.code, 0) << run->output();
  EXPECT_NE(st.code, -1) << "ended by a signal, not by the engine";
  expect_supply_safe(1s);
  expect_complete_rows(run_dir / "measurements.csv");
  resume_and_check();
}

// The same interruption, continued as the failure hint now says: the folder alone. It completes
// as the full form does, every point once.
TEST_F(ProcessFaults, SigintMidSweepResumedFromTheFolderAlone) {
  auto run = start_run({"--out", run_dir.string()});
  ASSERT_TRUE(wait_for_rows(*run, 3 * kSamplesPerPoint)) << run->output();
  run->signal(SIGINT);
  const ExitStatus st = run->wait(30s);
  EXPECT_NE(st.code, 0) << run->output();
  EXPECT_NE(run->output().find("continue it with `helmcal run --resume " + run_dir.string() + "`"), std::string::npos)
      << run->output();
  expect_supply_safe(1s);
  resume_and_check(true);
}

TEST_F(ProcessFaults, AnExistingRunFolderIsNeverClobbered) {
  fs::create_directories(run_dir);
  std::ofstream(run_dir / "measurements.csv") << "precious\n";
  auto run = start_run({"--out", run_dir.string()});
  const ExitStatus st = run->wait(30s);
  EXPECT_EQ(st.code, 2) << run->output();
  EXPECT_EQ(read_text(run_dir / "measurements.csv"), "precious\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(run_dir), fs::directory_iterator()), 1);
  const sim::SimSupplyState s = control->supply_state();
  EXPECT_FALSE(s.outputs_on) << "the refused run touched the supply";
}

}  // namespace

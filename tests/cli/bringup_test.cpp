// `helmcal simulate` in one process, the bring-up commands in others: the simulated lab is
// driven exactly as a real one, through the config it writes.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <memory>
#include <thread>

#include "hardware/lab_config.hpp"
#include "hardware/sim/sim_control_client.hpp"
#include "tests/support/eventually.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using helmcal::test_support::BackgroundProcess;
using helmcal::test_support::read_text;
using helmcal::test_support::RunResult;
using helmcal::test_support::TempDir;

class CliBringup : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch = std::make_unique<TempDir>("cli");
    dir = scratch->path();
    sim = std::make_unique<BackgroundProcess>(
        std::vector<std::string>{HELMCAL_BINARY, "simulate", "--write-config", (dir / "lab.yaml").string(),
                                 "--endpoints", (dir / "endpoints.json").string()},
        dir, dir / "simulate.out");
    // Both files: they are written one after the other. A generous bound, for a loaded machine;
    // a simulator that died is left for SetUp to report with its output.
    helmcal::testing::eventually(
        [&] { return (fs::exists(dir / "endpoints.json") && fs::exists(dir / "lab.yaml")) || sim->exited(); }, 30s);
  }
  static void TearDownTestSuite() {
    sim.reset();
    scratch.reset();
  }
  void SetUp() override {
    ASSERT_TRUE(fs::exists(dir / "lab.yaml")) << read_text(dir / "simulate.out");
  }

  RunResult run(const std::vector<std::string>& args, std::chrono::milliseconds limit = 20s) {
    std::vector<std::string> argv{HELMCAL_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    helmcal::test_support::Command command;
    command.args = argv;
    command.cwd = dir;
    command.timeout = limit;
    return helmcal::test_support::run(command);
  }
  std::string lab() const { return (dir / "lab.yaml").string(); }
  std::string control() const {
    std::ifstream in(dir / "endpoints.json");
    return nlohmann::json::parse(in).at("control").get<std::string>();
  }

  static inline std::unique_ptr<TempDir> scratch;
  static inline fs::path dir;
  static inline std::unique_ptr<BackgroundProcess> sim;
};

TEST_F(CliBringup, SimulatePrintsAndWritesItsEndpoints) {
  std::ifstream in(dir / "endpoints.json");
  const auto j = nlohmann::json::parse(in);
  for (const char* key : {"modbus", "sensor", "reference", "control"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    // The simulator writes endpoints.json before it prints them: wait for the print.
    const std::string endpoint = j.at(key).get<std::string>();
    EXPECT_TRUE(helmcal::testing::eventually(
        [&] { return read_text(dir / "simulate.out").find(endpoint) != std::string::npos; }))
        << key << " " << endpoint << " not in:\n" << read_text(dir / "simulate.out");
  }
  EXPECT_EQ(j.at("modbus").get<std::string>().rfind("127.0.0.1:", 0), 0u);
  const auto config = helmcal::hardware::load_lab_config(lab());
  EXPECT_EQ(config.simulation_control.value_or(""), j.at("control").get<std::string>());
}

TEST_F(CliBringup, CheckFromAnotherProcessPasses) {
  const auto r = run({"check", "--config", lab(), "--samples", "5"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("all instruments answer"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fixture"), std::string::npos) << r.output;
}

TEST_F(CliBringup, CheckFailsWhenAnInstrumentIsStalled) {
  helmcal::sim::SimControlClient control_client(control());
  helmcal::sim::SimSerialFaults stall;
  stall.stalled = true;
  control_client.set_serial_faults("reference", stall);
  const auto r = run({"check", "--config", lab(), "--samples", "3", "--timeout-ms", "300"});
  control_client.clear_faults();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto row = r.output.find("reference");
  ASSERT_NE(row, std::string::npos) << r.output;
  EXPECT_NE(r.output.find("FAILED", row), std::string::npos) << r.output;
}

TEST_F(CliBringup, ReadPrintsSamples) {
  const auto r = run({"read", "--config", lab(), "reference", "--count", "3"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  int rows = 0;
  std::istringstream in(r.output);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') {
      ++rows;
      // t, 3 raw, 3 field, |B|: a reference at the centre sees the ~48 uT ambient field.
      const double b = std::stod(line.substr(line.rfind(',', line.size() - 2) + 1));
      EXPECT_GT(b, 40.0);
      EXPECT_LT(b, 56.0);
    }
  }
  EXPECT_EQ(rows, 3) << r.output;
}

TEST_F(CliBringup, FieldHoldsThenLeavesTheCoilsOff) {
  const auto r = run({"field", "--config", lab(), "0", "0", "-20", "--hold-s", "0.2"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("-0.5000 A"), std::string::npos) << r.output;  // -20 uT / 40 uT/A on z
  const auto s = helmcal::sim::SimControlClient(control()).supply_state();
  EXPECT_FALSE(s.outputs_on);
  EXPECT_LT(s.setpoint_a.norm(), 1e-3);
}

TEST_F(CliBringup, FieldBeyondTheLimitIsRefusedBeforeAnythingMoves) {
  const auto r = run({"field", "--config", lab(), "500", "0", "0", "--hold-s", "0"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("supply.limits.max_current_a"), std::string::npos) << r.output;
}

TEST_F(CliBringup, BadConfigIsExitTwoWithItsLocation) {
  std::ofstream(dir / "bad.yaml") << read_text(lab()) << "colis: {}\n";
  const auto r = run({"check", "--config", (dir / "bad.yaml").string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown key 'colis'"), std::string::npos) << r.output;
}

TEST_F(CliBringup, CheckWithoutConfigUsesTheBuiltInSimulatedLab) {
  const auto r = run({"check", "--samples", "3"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("simulated in this process"), std::string::npos) << r.output;
}

// Last: stops the shared simulator.
TEST_F(CliBringup, ZSimulateStopsCleanlyOnSigterm) {
  const auto stopped = sim->stop(5s);
  EXPECT_FALSE(sim->timed_out());
  EXPECT_EQ(stopped.code, 0) << read_text(dir / "simulate.out");
  EXPECT_NE(read_text(dir / "simulate.out").find("stopped"), std::string::npos);
}

}  // namespace

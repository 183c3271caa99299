// `helmcal check` and `helmcal read sensor` against the bridge firmware in simavr
// (helmcal-avr-bridge), the rest of the lab from `helmcal simulate`: the lab config points the
// sensor at the emulated Arduino's pty, through a by-id style link, as a real lab would.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using helmcal::test_support::BackgroundProcess;
using helmcal::test_support::read_text;
using helmcal::test_support::RunResult;
using helmcal::test_support::TempDir;

bool wait_until_exists(const std::vector<fs::path>& files, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    bool all = true;
    for (const auto& f : files) all = all && fs::exists(f);
    if (all) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

class CliOnTheEmulatedFirmware : public ::testing::Test {
 protected:
  void SetUp() override {
    sim = std::make_unique<BackgroundProcess>(
        std::vector<std::string>{HELMCAL_BINARY, "simulate", "--write-config", (dir / "sim.yaml").string(),
                                 "--endpoints", (dir / "endpoints.json").string()},
        dir, dir / "simulate.out");
    ASSERT_TRUE(wait_until_exists({dir / "sim.yaml", dir / "endpoints.json"}, 30s)) << read_text(dir / "simulate.out");
  }
  void TearDown() override {
    if (bridge) bridge->stop(5s);
    if (sim) sim->stop(5s);
  }
  // The emulated Arduino with `chip` on its bus, and a lab config whose sensor is it.
  std::string start_bridge(const std::string& chip) {
    const fs::path link = dir / "usb-Arduino_Nano_HMC5883L-if00-port0";
    bridge = std::make_unique<BackgroundProcess>(
        std::vector<std::string>{HELMCAL_AVR_BRIDGE, "--chip", chip, "--field-ut", "20", "1.5", "43.5", "--link",
                                 link.string()},
        dir, dir / "bridge.out");
    EXPECT_TRUE(wait_until_exists({link}, 30s)) << read_text(dir / "bridge.out");
    std::ifstream in(dir / "endpoints.json");
    const std::string sim_sensor = nlohmann::json::parse(in).at("sensor").get<std::string>();
    std::string lab = read_text(dir / "sim.yaml");
    const auto at = lab.find(sim_sensor);
    EXPECT_NE(at, std::string::npos) << lab;
    lab.replace(at, sim_sensor.size(), link.string());
    std::ofstream(dir / "lab.yaml") << lab;
    return (dir / "lab.yaml").string();
  }
  RunResult run(const std::vector<std::string>& args) { return helmcal::test_support::run_helmcal(args, dir, 60s); }

  TempDir scratch{"fw-cli"};
  fs::path dir = scratch.path();
  std::unique_ptr<BackgroundProcess> sim;
  std::unique_ptr<BackgroundProcess> bridge;
};

TEST_F(CliOnTheEmulatedFirmware, CheckAndReadSensorPass) {
  const std::string lab = start_bridge("hmc5883l");
  const auto check = run({"check", "--config", lab, "--samples", "5"});
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("HMC5883L-BRIDGE 1.0 CHIP=H43"), std::string::npos) << check.output;
  const auto read = run({"read", "sensor", "--config", lab, "--count", "3"});
  EXPECT_EQ(read.exit_code, 0) << read.output;
  // 20, 1.5, 43.5 uT at 1090 LSb/Ga: 218, 16, 474 counts, printed back in uT.
  EXPECT_NE(read.output.find("20.0"), std::string::npos) << read.output;
  EXPECT_NE(read.output.find("43.48"), std::string::npos) << read.output;
}

TEST_F(CliOnTheEmulatedFirmware, CheckNamesAQmc5883lBoard) {
  const std::string lab = start_bridge("qmc5883l");
  const auto check = run({"check", "--config", lab, "--samples", "3"});
  EXPECT_EQ(check.exit_code, 1) << check.output;
  EXPECT_NE(check.output.find("QMC5883L at 0x0D"), std::string::npos) << check.output;
  EXPECT_NE(check.output.find("use a board that carries one"), std::string::npos) << check.output;
}

}  // namespace

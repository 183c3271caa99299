// On a lab whose monitor is the reference (config/simulated-drifting-reference-monitor.yaml): a
// procedure that reads the reference as the centre's field after the earth_field step moved it
// away, and `hil --ambient cancel`, which would need the reference at two places, each exit 2
// before anything is made, saying what to do.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"

namespace reference_monitor_cli_test {

using namespace helmcal;
namespace fs = std::filesystem;

const std::string kLab = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-drifting-reference-monitor.yaml";

TEST(ReferenceMonitorCli, ASecondEarthFieldAfterTheMoveExitsTwoAndMakesNothing) {
  test_support::TempDir dir("reference-monitor-cli");
  const fs::path procedure = dir.path() / "twice.yaml";
  std::ofstream(procedure) << "metadata: {name: twice}\nsteps:\n  - earth_field\n"
                              "  - sweep: {orientation: initial, points: 10}\n  - earth_field\n";
  const fs::path out = dir.path() / "runs";
  const auto r = test_support::run_app("run", procedure.string() + " --config " + kLab + " --yes --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(procedure.string() + ":5:5: a second earth_field"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("give the lab a separate monitor magnetometer"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ReferenceMonitorCli, HilWithAmbientCancelExitsTwoSayingToGiveTheLabASeparateMonitor) {
  test_support::TempDir dir("reference-monitor-hil-cli");
  const fs::path run = dir.path() / "run";
  const auto r = test_support::run_app(
      "hil", "--config " + kLab + " --ambient cancel --listen 127.0.0.1:0 --yes --wait-s 0 --out " + run.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is the reference magnetometer (monitor: use: reference)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("give the lab a separate monitor"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(run));
}

}  // namespace reference_monitor_cli_test

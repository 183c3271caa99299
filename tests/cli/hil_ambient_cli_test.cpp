// `helmcal hil --ambient` (docs/hil.md, "The ambient field"): a mode the lab cannot have, or a word
// that is not a mode, exits 2 before anything is made.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"

namespace hil_ambient_cli_test {

using namespace helmcal;
namespace fs = std::filesystem;

TEST(HilAmbientCli, CancelOnALabWithoutAMonitorOrAnUnknownModeExitsTwoAndMakesNothing) {
  test_support::TempDir dir("hil-ambient-cli");
  const fs::path run = dir.path() / "run";
  // The built-in simulated lab has no monitor.
  const auto no_monitor = test_support::run_app("hil", "--ambient cancel --listen 127.0.0.1:0 --yes --wait-s 0 --out " +
                                                           run.string());
  EXPECT_EQ(no_monitor.exit_code, 2) << no_monitor.output;
  EXPECT_NE(no_monitor.output.find("--ambient cancel needs a monitor magnetometer"), std::string::npos)
      << no_monitor.output;
  EXPECT_FALSE(fs::exists(run));
  const auto unknown = test_support::run_app("hil", "--ambient cancle --listen 127.0.0.1:0 --yes --wait-s 0 --out " +
                                                        run.string());
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("--ambient"), std::string::npos) << unknown.output;
  EXPECT_FALSE(fs::exists(run));
  // With a monitor but E_hat and K from a cage file: no monitor baseline to cancel with.
  const auto with_cage = test_support::run_app(
      "hil", "--config " + std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-drifting.yaml --cage " +
                 (dir.path() / "cage.json").string() + " --ambient cancel --listen 127.0.0.1:0 --yes --wait-s 0 --out " +
                 run.string());
  EXPECT_EQ(with_cage.exit_code, 2) << with_cage.output;
  EXPECT_NE(with_cage.output.find("holds no monitor baseline"), std::string::npos) << with_cage.output;
  EXPECT_FALSE(fs::exists(run));
}

}  // namespace hil_ambient_cli_test

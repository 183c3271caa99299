// `helmcal read monitor` (docs/bring-up.md): the lab's monitor magnetometer printed as the other
// instruments are; a lab without one is told so, exit 2.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "tests/support/subprocess.hpp"

namespace read_monitor_test {

using namespace helmcal;

TEST(ReadMonitorCli, TheMonitorsSamplesPrintAndALabWithoutOneExitsTwo) {
  const auto o = test_support::run_app(
      "read", "--config " + std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-drifting.yaml monitor --count 3");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("# monitor magnetometer"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("FLUXGATE-MONITOR-SIM"), std::string::npos) << o.output;
  // Three rows of t_s,raw,...,b_ut: the ambient field at the monitor's place, about 48 uT.
  std::istringstream lines(o.output);
  std::string line;
  int rows = 0;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#' || line.find(',') == std::string::npos) continue;
    const double b_ut = std::stod(line.substr(0, line.rfind(',')).substr(line.substr(0, line.rfind(',')).rfind(',') + 1));
    EXPECT_NEAR(b_ut, 47.9, 1.0) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 3) << o.output;
  const auto none = test_support::run_app("read", "monitor --count 1");
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("has no monitor magnetometer"), std::string::npos) << none.output;
}

}  // namespace read_monitor_test

// A third-party Modbus client, Debian's mbpoll, reads and writes the simulated supply.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <string>
#include <thread>

#include "modbus_sim_fixture.hpp"
#include "support/shell.hpp"
#include "tests/support/subprocess.hpp"

namespace helmcal::sim {
namespace {

using helmcal::testing::have_program;

using namespace std::chrono_literals;


// mbpoll numbers references from 1 by default; -0 makes them 0-based like the register map.
std::string mbpoll(int port, const std::string& args) {
  return "timeout 20 mbpoll -m tcp -a 1 -0 -1 -o 1 -p " + std::to_string(port) + " " + args + " 127.0.0.1";
}

TEST(ModbusMbpoll, ReadsInputRegistersAndWritesAHoldingRegister) {
  if (!have_program("mbpoll")) GTEST_SKIP() << "mbpoll is not on PATH (Debian: apt-get install mbpoll); skipping the third-party client check";
  SimSupplyConfig c;
  c.slew_a_per_s = 0;
  c.readback_noise_a = 0;
  ManualClock clock;  // the simulated coils' time: advanced below instead of slept
  testing::SimSupplyRig rig(c, 0.001, clock);

  // Write holding 0 (x setpoint) = 4000 counts = 0.4 A, and holding 3 = 1 (outputs on).
  test_support::RunResult shell;
  std::string out = (shell = test_support::run_shell(mbpoll(rig.server.port(), "-t 4 -r 0") + " 4000")).output;
  ASSERT_EQ(shell.exit_code, 0) << out;
  out = (shell = test_support::run_shell(mbpoll(rig.server.port(), "-t 4 -r 3") + " 1")).output;
  ASSERT_EQ(shell.exit_code, 0) << out;
  EXPECT_NEAR(rig.supply.setpoint_a()(0), 0.4, 1e-9);
  EXPECT_TRUE(rig.supply.outputs_on());
  clock.advance(30ms);  // the coil settles (L/R = 1 ms)

  // Read input 0..6: measured currents, voltages, status.
  out = (shell = test_support::run_shell(mbpoll(rig.server.port(), "-t 3 -r 0 -c 7"))).output;
  ASSERT_EQ(shell.exit_code, 0) << out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(\[0\]:\s*(-?\d+))"))) << out;
  EXPECT_EQ(std::stoi(m[1]), 4000) << out;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(\[6\]:\s*(-?\d+))"))) << out;
  EXPECT_EQ(std::stoi(m[1]), 0) << out;

  // A write the supply refuses (3.2 A, beyond its 3 A) comes back as a Modbus exception.
  out = (shell = test_support::run_shell(mbpoll(rig.server.port(), "-t 4 -r 1") + " 32000")).output;
  EXPECT_NE(shell.exit_code, 0) << out;
  EXPECT_DOUBLE_EQ(rig.supply.setpoint_a()(1), 0.0);
}

}  // namespace
}  // namespace helmcal::sim

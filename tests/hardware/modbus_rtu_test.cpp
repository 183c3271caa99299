// The simulated supply over Modbus RTU on linked pseudo-terminals: the driver and Debian's mbpoll
// (in RTU mode, as on a USB serial port) as clients.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <string>

#include "hardware/hardware_error.hpp"
#include "hardware/modbus/modbus_coil_supply.hpp"
#include "hardware/sim/modbus_rtu_server.hpp"
#include "modbus_sim_fixture.hpp"
#include "support/shell.hpp"
#include "tests/support/subprocess.hpp"

namespace helmcal::sim {
namespace {

using helmcal::testing::mbpoll_rtu;
using helmcal::testing::have_program;

using namespace std::chrono_literals;

struct RtuRig {
  explicit RtuRig(Clock& clock = real_clock())
      : world(testing::SimSupplyRig::world_config(0.001), clock), supply(world, testing::SimSupplyRig::quiet()),
        server(supply) {
    server.start();
  }
  // The driver's config for the simulated supply over RTU on the client's pseudo-terminal.
  hardware::SupplyConfig driver_config(const std::string& extra = "") const {
    auto c = testing::sim_supply_config(1, extra);
    c.link.kind = hardware::ModbusLinkConfig::Kind::rtu;
    c.link.rtu.device = server.client_path();
    c.link.rtu.baud = server.baud();
    hardware::validate_supply_config(c);
    return c;
  }
  World world;
  SimSupply supply;
  ModbusRtuServer server;
};

TEST(ModbusRtu, DriverRampsAndReadsBackOverRtu) {
  RtuRig rig;
  EXPECT_EQ(rig.server.client_path().rfind("/dev/pts/", 0), 0u) << rig.server.client_path();
  hardware::ModbusCoilSupply supply(rig.driver_config());
  supply.activate();
  supply.set_currents({0.5, -0.25, 0.1});
  const Vec3 rb = supply.read_currents();
  EXPECT_NEAR(rb(0), 0.5, 0.005);
  EXPECT_NEAR(rb(1), -0.25, 0.005);
  EXPECT_NEAR(rig.supply.setpoint_a()(2), 0.1, 1e-9);
  EXPECT_NE(supply.describe().find("Modbus RTU " + rig.server.client_path()), std::string::npos) << supply.describe();
  supply.deactivate();
  EXPECT_FALSE(rig.supply.outputs_on());
  EXPECT_GT(rig.server.stats().requests, 10u);
}

// Dropped and late replies on a serial line: the driver waits them out, flushes and retries.
TEST(ModbusRtu, RecoversFromDroppedAndLateRepliesOnTheSerialLine) {
  RtuRig rig;
  ModbusFaults f;
  f.drop_probability = 0.1;
  f.late_probability = 0.1;
  f.late_ms = 150;  // beyond the 100 ms response timeout: arrives while the next request waits
  f.seed = 3;
  rig.server.set_faults(f);
  hardware::ModbusCoilSupply supply(rig.driver_config("link: {retries: 4}"));
  supply.activate();
  supply.set_currents({0.3, 0.2, 0.1});
  const Vec3 rb = supply.read_currents();
  EXPECT_NEAR(rb(0), 0.3, 0.005);
  EXPECT_NEAR(rb(2), 0.1, 0.005);
  supply.deactivate();
  EXPECT_GT(rig.server.stats().dropped + rig.server.stats().late, 0u) << "the faults were exercised";
  EXPECT_GT(supply.link_stats().failures, 0u);
}

// A unit id the RTU unit does not have: the unit stays silent (as on a bus), and the error names
// the device path and the unit id.
TEST(ModbusRtu, AnotherUnitIdIsSilentAndNamed) {
  RtuRig rig;
  hardware::ModbusCoilSupply supply(rig.driver_config("channel_defaults: {unit_id: 7}\nlink: {retries: 0}"));
  try {
    supply.configure();
    FAIL() << "unit 7 answered";
  } catch (const hardware::HardwareError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(rig.server.client_path()), std::string::npos) << m;
    EXPECT_NE(m.find("unit 7"), std::string::npos) << m;
  }
}


TEST(ModbusRtu, MbpollInRtuModeReadsAndWritesTheSimulatedRegisters) {
  if (!have_program("mbpoll")) GTEST_SKIP() << "mbpoll is not on PATH (Debian: apt-get install mbpoll)";
  ManualClock clock;
  RtuRig rig(clock);
  const std::string dev = rig.server.client_path();
  test_support::RunResult shell;
  std::string out = (shell = test_support::run_shell(mbpoll_rtu(dev, "-t 4 -r 0") + " 4000")).output;  // x setpoint 0.4 A
  ASSERT_EQ(shell.exit_code, 0) << out;
  out = (shell = test_support::run_shell(mbpoll_rtu(dev, "-t 4 -r 3") + " 1")).output;  // outputs on
  ASSERT_EQ(shell.exit_code, 0) << out;
  EXPECT_NEAR(rig.supply.setpoint_a()(0), 0.4, 1e-9);
  EXPECT_TRUE(rig.supply.outputs_on());
  clock.advance(30ms);
  out = (shell = test_support::run_shell(mbpoll_rtu(dev, "-t 3 -r 0 -c 7"))).output;
  ASSERT_EQ(shell.exit_code, 0) << out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(\[0\]:\s*(-?\d+))"))) << out;
  EXPECT_NEAR(std::stoi(m[1]), 4000, 10) << "0.4 A with the readback noise: " << out;
  // A value the supply refuses comes back as an exception over RTU too.
  out = (shell = test_support::run_shell(mbpoll_rtu(dev, "-t 4 -r 1") + " 32000")).output;
  EXPECT_NE(shell.exit_code, 0) << out;
  EXPECT_DOUBLE_EQ(rig.supply.setpoint_a()(1), 0.0);
}

}  // namespace
}  // namespace helmcal::sim

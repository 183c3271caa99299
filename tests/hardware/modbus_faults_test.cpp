// Each injected Modbus fault ends in a recovery or a clear error within a bounded time:
// dropped replies, late replies, exception replies, closed connections, a vanished server, and
// a killed client (the device watchdog turns the outputs off).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <thread>

#include "hardware/hardware_error.hpp"
#include "hardware/modbus/modbus_coil_supply.hpp"
#include "modbus_sim_fixture.hpp"
#include "support/eventually.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"


namespace helmcal::hardware {
namespace {

using namespace std::chrono_literals;
using testing::SimSupplyRig;
using testing::sim_supply_config;
using SteadyClock = std::chrono::steady_clock;

// Guards against a hang, not a performance figure: far above the configured worst case.
constexpr auto kHangGuard = 20s;

// The lab's readback tolerance, and what a reading after the settle may add to it: the settle ends
// on the first reading inside the tolerance while the coil is still closing in, so the next reading
// can lie outside by its noise (SimSupplyRig::quiet, 0.2 mA rms; five sigma).
constexpr double kToleranceA = 0.005;
constexpr double kNextReadingMarginA = 5 * 0.0002;

// A short sweep over a few points, as the sequencer would run it.
void sweep(ModbusCoilSupply& supply) {
  for (const Vec3& p : {Vec3(0.2, 0.0, 0.0), Vec3(0.0, -0.3, 0.1), Vec3(-0.4, 0.2, 0.3), Vec3(0.0, 0.0, 0.0)}) {
    supply.set_currents(p);
    EXPECT_LE((supply.settled_currents() - p).cwiseAbs().maxCoeff(), kToleranceA);
    EXPECT_LT((supply.read_currents() - p).cwiseAbs().maxCoeff(), kToleranceA + kNextReadingMarginA);
  }
}

std::string faults_config() {
  return "link: {type: tcp, host: 127.0.0.1, port: PORT, response_timeout_ms: 40, retries: 6, reconnect_attempts: 3, "
         "reconnect_backoff_ms: 5, reconnect_backoff_max_ms: 20}";
}

SupplyConfig config_for(const SimSupplyRig& rig) {
  auto text = faults_config();
  text.replace(text.find("PORT"), 4, std::to_string(rig.server.port()));
  return sim_supply_config(rig.server.port(), text);
}

TEST(ModbusFaults, RecoversFromDroppedReplies) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(config_for(rig));
  supply.activate();
  rig.server.set_faults({.drop_probability = 0.15, .seed = 3});
  sweep(supply);
  EXPECT_GT(rig.server.stats().dropped, 0u);
  EXPECT_GT(supply.link_stats().failures, 0u);
  rig.server.set_faults({});
}

TEST(ModbusFaults, RecoversFromLateReplies) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(config_for(rig));
  supply.activate();
  // 60 ms late against a 40 ms timeout: the reply arrives after the driver gave up on it.
  rig.server.set_faults({.late_probability = 0.2, .late_ms = 60, .seed = 5});
  sweep(supply);
  EXPECT_GT(rig.server.stats().late, 0u);
  EXPECT_GT(supply.link_stats().reconnects, 0u) << "a fresh connection drops the stale reply";
  rig.server.set_faults({});
}

TEST(ModbusFaults, RecoversFromExceptionReplies) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(config_for(rig));
  supply.activate();
  rig.server.set_faults({.exception_probability = 0.2, .exception_code = 6, .seed = 11});
  sweep(supply);
  EXPECT_GT(rig.server.stats().exceptions, 0u);
}

TEST(ModbusFaults, RecoversFromAConnectionClosedMidSweep) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(config_for(rig));
  supply.activate();
  supply.set_currents({0.3, 0.0, 0.0});
  rig.server.close_connections();
  sweep(supply);
  EXPECT_GE(supply.link_stats().reconnects, 1u);
  // And a server that closes every connection after a handful of requests.
  rig.server.set_faults({.close_after_requests = 7});
  sweep(supply);
  EXPECT_GE(supply.link_stats().reconnects, 3u);
}

TEST(ModbusFaults, PersistentDropsEndInAClearError) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(config_for(rig));
  supply.activate();
  rig.server.set_faults({.drop_probability = 1.0});
  const auto t0 = SteadyClock::now();
  try {
    supply.set_currents({0.5, 0.0, 0.0});
    FAIL() << "no error";
  } catch (const HardwareError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("test supply"), std::string::npos) << m;
    EXPECT_NE(m.find("unit 1"), std::string::npos) << m;
    // The first request: the ramp's first write (there is no status read before a change).
    EXPECT_NE(m.find("holding 0 (x setpoint)"), std::string::npos) << m;
    EXPECT_NE(m.find("no valid reply after 7 attempt(s)"), std::string::npos) << m;
    EXPECT_NE(m.find("check"), std::string::npos) << m;
  }
  EXPECT_LT(SteadyClock::now() - t0, kHangGuard);
  supply.deactivate();  // must not throw, whatever the link does
  rig.server.set_faults({});
}

TEST(ModbusFaults, PersistentExceptionsEndInAClearError) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(config_for(rig));
  supply.activate();
  rig.server.set_faults({.exception_probability = 1.0, .exception_code = 4});
  try {
    supply.read_currents();
    FAIL() << "no error";
  } catch (const HardwareError& e) {
    // One read of input 0..6: the three readbacks and the status (block_reads).
    EXPECT_NE(std::string(e.what()).find("input 0 (x readback, y readback, z readback, x status)"), std::string::npos)
        << e.what();
  }
}

TEST(ModbusFaults, RegisterOutsideTheDeviceIsRefusedAtOnce) {
  SimSupplyRig rig;
  auto c = config_for(rig);
  c.channels[1].readback.ref.address = 50;  // the simulated supply has input 0..6
  ModbusCoilSupply supply(c);
  try {
    supply.configure();
    FAIL() << "no error";
  } catch (const HardwareError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("refused"), std::string::npos) << m;
    EXPECT_NE(m.find("input 50 (y readback)"), std::string::npos) << m;
  }
  EXPECT_EQ(supply.link_stats().failures, 1u) << "a refusal is not retried";
}

TEST(ModbusFaults, VanishedServerEndsInAClearError) {
  auto rig = std::make_unique<SimSupplyRig>();
  ModbusCoilSupply supply(config_for(*rig));
  supply.activate();
  supply.set_currents({0.2, 0.0, 0.0});
  rig.reset();  // server and supply gone: connection refused from now on
  const auto t0 = SteadyClock::now();
  try {
    supply.set_currents({0.3, 0.0, 0.0});
    FAIL() << "no error";
  } catch (const HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot connect"), std::string::npos) << e.what();
  }
  EXPECT_LT(SteadyClock::now() - t0, kHangGuard);
  supply.deactivate();
  EXPECT_LT(SteadyClock::now() - t0, kHangGuard);
}

// The client is a separate process (tests/hardware/helpers/modbus_watchdog_child.cpp): it
// activates, sets 0.7 A on x and holds, its keep-alive feeding the watchdog, until killed.
TEST(ModbusFaults, WatchdogTurnsOutputsOffWhenTheClientIsKilled) {
  SimSupplyRig rig;
  const std::string supply_yaml =
      testing::sim_supply_yaml(rig.server.port(), "watchdog: {table: holding, address: 4, timeout_ms: 150}");
  test_support::TempDir logs("watchdog-child");
  // Killed when the handle goes, whatever fails below: never left behind.
  test_support::BackgroundProcess child({HELMCAL_WATCHDOG_CHILD, supply_yaml}, {}, logs.path() / "child.log");

  auto deadline = SteadyClock::now() + 15s;
  while (SteadyClock::now() < deadline && !(rig.supply.outputs_on() && rig.supply.setpoint_a()(0) > 0.69)) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(rig.supply.outputs_on()) << "the child never turned the outputs on: " << child.output();
  // What is tested is that nothing happens for a while: no condition to wait for. 400 ms is over
  // two and a half watchdog periods, so only the keep-alive can hold the outputs on.
  std::this_thread::sleep_for(400ms);
  EXPECT_TRUE(rig.supply.outputs_on()) << "keep-alive did not feed the watchdog";
  ASSERT_FALSE(child.exited()) << child.output();
  EXPECT_EQ(child.kill().signal, SIGKILL);

  deadline = SteadyClock::now() + 5s;
  while (SteadyClock::now() < deadline && rig.supply.outputs_on()) std::this_thread::sleep_for(5ms);
  EXPECT_FALSE(rig.supply.outputs_on()) << "watchdog did not turn the outputs off";
  EXPECT_EQ(rig.supply.setpoint_a(), Vec3::Zero());
  EXPECT_NE(rig.supply.status_bits() & (1u << sim::SimSupply::kWatchdogExpired), 0u);
  EXPECT_TRUE(testing::eventually([&] { return rig.world.coil_current_a().cwiseAbs().maxCoeff() < 0.01; }))
      << "coil current decayed to zero";
}

}  // namespace
}  // namespace helmcal::hardware

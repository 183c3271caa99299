// The Modbus coil supply driver against the simulated supply over real loopback TCP: lifecycle,
// limits, slew, readback, trips, and the Riden map against a recording server.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <thread>

#include "common/clock.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/modbus/modbus_coil_supply.hpp"
#include "modbus_sim_fixture.hpp"
#include "modbus_test_server.hpp"

namespace helmcal::hardware {
namespace {

using namespace std::chrono_literals;
using testing::SimSupplyRig;
using testing::sim_supply_config;

TEST(ModbusSupply, SetsReadsAndDeactivates) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(sim_supply_config(rig.server.port()));
  EXPECT_NE(supply.describe().find(rig.server.endpoint()), std::string::npos) << supply.describe();
  supply.configure();
  supply.activate();
  EXPECT_TRUE(rig.supply.outputs_on());
  const Vec3 target(0.5, -0.25, 1.0);
  supply.set_currents(target);
  EXPECT_TRUE(rig.supply.setpoint_a().isApprox(target, 1e-9)) << rig.supply.setpoint_a().transpose();
  EXPECT_LT((supply.read_currents() - target).cwiseAbs().maxCoeff(), 0.005);
  EXPECT_LT((rig.world.coil_current_a() - target).cwiseAbs().maxCoeff(), 0.005);
  const auto st = supply.status();
  EXPECT_TRUE(st.outputs_on);
  EXPECT_TRUE(st.faults.empty());
  EXPECT_TRUE(st.setpoint_a.isApprox(target));
  supply.deactivate();
  EXPECT_FALSE(rig.supply.outputs_on());
  EXPECT_EQ(rig.supply.setpoint_a(), Vec3::Zero());
  supply.deactivate();  // again: still safe
  EXPECT_FALSE(supply.status().outputs_on);
}

TEST(ModbusSupply, OverLimitIsRefusedBeforeAnyWrite) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(sim_supply_config(rig.server.port(), "limits: {max_current_a: 1.0, max_slew_a_per_s: 100, "
                                                               "readback_tolerance_a: 0.005}"));
  supply.activate();
  supply.set_currents({0.3, 0.0, 0.0});
  const auto before = rig.server.stats().requests;
  EXPECT_THROW(supply.set_currents({0.3, 1.01, 0.0}), LimitError);
  EXPECT_THROW(supply.set_currents({std::nan(""), 0.0, 0.0}), LimitError);
  EXPECT_EQ(rig.server.stats().requests, before) << "nothing sent for a refused request";
  EXPECT_DOUBLE_EQ(rig.supply.setpoint_a()(1), 0.0);
  try {
    supply.set_currents({0.0, 0.0, -1.5});
  } catch (const LimitError& e) {
    EXPECT_NE(std::string(e.what()).find("over the limit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_current_a"), std::string::npos) << e.what();
  }
}

TEST(ModbusSupply, SettingCurrentsNeedsActivation) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(sim_supply_config(rig.server.port()));
  supply.configure();
  EXPECT_THROW(supply.set_currents({0.1, 0, 0}), HardwareError);
  EXPECT_FALSE(rig.supply.outputs_on());
}

TEST(ModbusSupply, RampsAtTheSlewLimit) {
  // A recording server plays the device so every setpoint write is seen in order.
  testing::ModbusTestServer server({1});
  server.on_write([](int, modbus_mapping_t& m) {
    for (int i = 0; i < 3; ++i) m.tab_input_registers[i] = m.tab_registers[3] ? m.tab_registers[i] : 0;
  });
  const double slew = 20.0;  // A/s, at 10 ms steps: 0.2 A per step
  ManualClock clock;
  ModbusCoilSupply supply(sim_supply_config(
      server.port(), "limits: {max_current_a: 2.0, max_slew_a_per_s: 20.0, readback_tolerance_a: 0.001}\n"
                     "ramp_step_ms: 10\nwatchdog: null"), clock);
  supply.activate();
  server.clear_requests();
  const auto t0 = clock.now();
  supply.set_currents({1.0, -0.5, 0.0});
  const auto elapsed = clock.now() - t0;
  std::vector<double> x;
  for (const auto& r : server.requests()) {
    if (r.function == MODBUS_FC_WRITE_SINGLE_REGISTER && r.address == 0) x.push_back(static_cast<std::int16_t>(r.values[0]) * 1e-4);
  }
  ASSERT_EQ(x.size(), 5u) << "1 A at 0.2 A per step";
  double prev = 0;
  for (double v : x) {
    EXPECT_LE(v - prev, slew * 0.010 + 1e-4);
    EXPECT_GT(v, prev);
    prev = v;
  }
  EXPECT_DOUBLE_EQ(x.back(), 1.0);
  // The recording server's readback follows at once, so the settle wait adds no time.
  EXPECT_EQ(elapsed, 40ms) << "four waits of ramp_step between five steps";
}

TEST(ModbusSupply, WaitsForTheCoilToSettle) {
  // L/R = 30 ms: the readback trails the setpoint, and the driver polls until it is in tolerance.
  ManualClock clock;
  SimSupplyRig rig(SimSupplyRig::quiet(), 0.030, clock);
  ModbusCoilSupply supply(sim_supply_config(rig.server.port()), clock);
  supply.activate();
  const auto t0 = clock.now();
  supply.set_currents({1.5, 0.0, -1.5});
  // The ramp (100 A/s in 5 ms steps of 0.5 A) takes 10 ms; the coil then trails by about 1.3 A,
  // which takes 30 ms * ln(1.3 / 0.005) = 167 ms to come within the 5 mA tolerance. The driver
  // waited that long, polling, and not much longer.
  EXPECT_GE(clock.now() - t0, 150ms);
  EXPECT_LT(clock.now() - t0, 300ms);
  const Vec3 rb = supply.read_currents();
  EXPECT_NEAR(rb(0), 1.5, 0.006);
  EXPECT_NEAR(rb(2), -1.5, 0.006);
}

TEST(ModbusSupply, ReadbackOutOfToleranceIsAClearError) {
  // A coil that takes seconds to settle (or an open circuit) against a 100 ms settle timeout.
  ManualClock clock;
  SimSupplyRig rig(SimSupplyRig::quiet(), 5.0, clock);
  ModbusCoilSupply supply(sim_supply_config(rig.server.port(), "settle_timeout_ms: 100"), clock);
  supply.activate();
  try {
    supply.set_currents({1.0, 0.0, 0.0});
    FAIL() << "no readback error";
  } catch (const HardwareError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("readback not within"), std::string::npos) << m;
    EXPECT_NE(m.find("x reads"), std::string::npos) << m;
    EXPECT_NE(m.find("check the coil wiring"), std::string::npos) << m;
  }
  supply.deactivate();
  EXPECT_FALSE(rig.supply.outputs_on());
}

TEST(ModbusSupply, TripIsReportedByName) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(sim_supply_config(rig.server.port()));
  supply.activate();
  supply.set_currents({0.4, 0.4, 0.4});
  rig.supply.trip(sim::SimSupply::kOverTemperature);
  try {
    supply.set_currents({0.5, 0.4, 0.4});
    FAIL() << "trip not reported";
  } catch (const HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("over-temperature"), std::string::npos) << e.what();
  }
  const auto st = supply.status();
  EXPECT_FALSE(st.outputs_on);
  ASSERT_EQ(st.faults.size(), 1u);
  EXPECT_NE(st.faults[0].find("over-temperature"), std::string::npos);
  // Activating again acknowledges the trip (the simulated supply clears latched bits on enable).
  supply.activate();
  supply.set_currents({0.1, 0.0, 0.0});
  EXPECT_TRUE(supply.status().faults.empty());
}

TEST(ModbusSupply, KeepAliveFeedsTheDeviceWatchdog) {
  SimSupplyRig rig;
  ModbusCoilSupply supply(sim_supply_config(rig.server.port(),
                                            "watchdog: {table: holding, address: 4, timeout_ms: 80}"));
  supply.activate();
  EXPECT_EQ(rig.supply.watchdog_timeout(), 80ms);
  supply.set_currents({0.2, 0.0, 0.0});
  std::this_thread::sleep_for(400ms);  // idle for five watchdog periods: only the keep-alive talks
  EXPECT_TRUE(rig.supply.outputs_on());
  EXPECT_EQ(rig.supply.status_bits() & (1u << sim::SimSupply::kWatchdogExpired), 0u);
}

// Three RD6006 and a relay board, each a recording server on its own port as the Riden preset's
// four links are (a unit per USB port, each at the factory address 1).
struct RidenLab {
  RidenLab() {
    for (int i = 0; i < 3; ++i) {
      units[i].on_write([](int, modbus_mapping_t& m) {
        m.tab_registers[11] = m.tab_registers[18] ? m.tab_registers[9] : 0;  // I-OUT follows I-SET
      });
      units[i].set_holding(1, 0, 60062);  // model id of an RD6006
    }
  }
  // The preset with each link pointed at its server; `extra` is merged on top (YAML).
  SupplyConfig config(const std::string& extra = "", const std::string& preset = "riden-rd6006.yaml") {
    std::string links;
    const char* names[] = {"x", "y", "z", "relay"};
    for (int i = 0; i < 4; ++i) {
      const int port = i < 3 ? units[i].port() : relay.port();
      links += std::string(i ? ", " : "") + names[i] + ": {type: tcp, host: 127.0.0.1, port: " + std::to_string(port) +
               ", max_requests_per_s: 0, response_timeout_ms: 100, retries: 1, reconnect_attempts: 1}";
    }
    YAML::Node node = YAML::Load("register_map: " + testing::preset_path(preset) + "\nlinks: {" + links +
                                 "}\nlimits: {max_current_a: 3.0, max_slew_a_per_s: 50.0, readback_tolerance_a: 0.002}\n"
                                 "ramp_step_ms: 2\nsettle_timeout_ms: 300\npoll_interval_ms: 1");
    if (!extra.empty()) {
      for (const auto& entry : YAML::Load(extra)) node[entry.first.as<std::string>()] = entry.second;
    }
    return parse_supply_config(node, "lab.yaml");
  }
  std::array<testing::ModbusTestServer, 3> units{testing::ModbusTestServer({1}), testing::ModbusTestServer({1}),
                                                 testing::ModbusTestServer({1})};
  testing::ModbusTestServer relay{{1}};
};

// The Riden map against recording servers: the driver writes only I-SET (9), output enable (18)
// and the relay coils, and reverses a channel only as ramp to 0, output off, flip, output on,
// ramp up.
TEST(ModbusSupply, RidenMapWritesOnlyItsRegistersAndFlipsSafely) {
  RidenLab lab;
  auto c = lab.config();
  auto& x = lab.units[0];
  {
    ModbusCoilSupply supply(c);
    supply.activate();
    supply.set_currents({0.5, 0.3, 0.2});
    x.clear_requests();
    lab.relay.clear_requests();
    supply.set_currents({-0.5, 0.3, 0.2});  // x reverses
    const Vec3 rb = supply.read_currents();
    EXPECT_NEAR(rb(0), -0.5, 0.002);
    EXPECT_NEAR(rb(1), 0.3, 0.002);
    EXPECT_TRUE(lab.relay.coil(1, 0));
    EXPECT_FALSE(lab.relay.coil(1, 1));

    // x's unit sees I-SET down to 0, output off, output on, I-SET up; the relay board (its own
    // link) is written exactly once, for x.
    int stage = 0;  // 0 ramping down, 1 at zero, 2 off, 3 on again
    int relay_writes = 0;
    for (const auto& r : lab.relay.requests()) relay_writes += r.values.empty() ? 0 : 1;
    EXPECT_EQ(relay_writes, 1);
    for (const auto& r : x.requests()) {
      if (r.values.empty()) continue;
      if (r.address == 9) {
        if (stage == 0 && r.values[0] == 0) stage = 1;
        else EXPECT_TRUE(stage == 0 || stage == 3) << "I-SET written with the output off";
      } else if (r.address == 18) {
        if (r.values[0] == 0) {
          EXPECT_EQ(stage, 1) << "output off only at zero current";
          stage = 2;
        } else {
          EXPECT_EQ(stage, 2);
          stage = 3;
        }
      }
    }
    EXPECT_EQ(stage, 3);
    supply.deactivate();
  }
  bool saw_write = false;
  for (auto& unit : lab.units) {
    for (const auto& r : unit.requests()) {
      if (r.values.empty()) continue;
      saw_write = true;
      EXPECT_TRUE(r.address == 9 || r.address == 18) << "wrote address " << r.address;
    }
    EXPECT_EQ(unit.holding(1, 18), 0) << "output off";
  }
  for (const auto& r : lab.relay.requests()) {
    if (r.values.empty()) continue;
    EXPECT_TRUE(r.function == MODBUS_FC_WRITE_SINGLE_COIL && r.address <= 2) << "relay address " << r.address;
  }
  EXPECT_TRUE(saw_write);
}

// A unit that answers another model's id (an RD6012 on the y port): refused at activation before
// anything is written, naming what was found and the preset that fits it.
TEST(ModbusSupply, WrongRidenModelIsRefusedBeforeAnyWrite) {
  RidenLab lab;
  lab.units[1].set_holding(1, 0, 60121);
  ModbusCoilSupply supply(lab.config());
  try {
    supply.activate();
    FAIL() << "an RD6012 was driven with the RD6006 map";
  } catch (const LimitError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("model id 60121"), std::string::npos) << m;
    EXPECT_NE(m.find("expects 60060-60064"), std::string::npos) << m;
    EXPECT_NE(m.find("presets/riden-rd6012.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("link y"), std::string::npos) << "names the link: " << m;
    EXPECT_NE(m.find("nothing was written"), std::string::npos) << m;
  }
  for (auto* server : {&lab.units[0], &lab.units[1], &lab.units[2], &lab.relay}) {
    for (const auto& r : server->requests()) EXPECT_TRUE(r.values.empty()) << "wrote address " << r.address;
  }
  // The right preset for it drives it.
  lab.units[1].set_holding(1, 0, 60062);
  EXPECT_NO_THROW(ModbusCoilSupply(lab.config()).activate());
}

// Each link is its own connection: a unit that is gone is named by its link and endpoint, and the
// other links' units were not disturbed.
TEST(ModbusSupply, FaultOnOneLinkNamesThatLinksDevice) {
  RidenLab lab;
  ModbusCoilSupply supply(lab.config());
  supply.activate();
  supply.set_currents({0.2, 0.2, 0.2});
  const int z_port = lab.units[2].port();
  lab.units[2].set_silent(true);
  try {
    supply.set_currents({0.3, 0.3, 0.3});
    FAIL() << "z's unit is gone";
  } catch (const HardwareError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("(link z)"), std::string::npos) << m;
    EXPECT_NE(m.find("127.0.0.1:" + std::to_string(z_port)), std::string::npos) << m;
  }
  supply.deactivate();
  EXPECT_EQ(lab.units[0].holding(1, 18), 0) << "x output off after the fault";
  EXPECT_EQ(lab.units[1].holding(1, 18), 0) << "y output off after the fault";
}

// max_requests_per_s spaces the requests on that link, and only on that link.
TEST(ModbusSupply, PacedLinkSpacesItsRequests) {
  RidenLab lab;
  auto c = lab.config();
  link_config(c, "x").max_requests_per_s = 50;  // at least 20 ms apart
  ModbusCoilSupply supply(c);
  supply.activate();
  lab.units[0].clear_requests();
  lab.units[1].clear_requests();
  const auto start = std::chrono::steady_clock::now();
  (void)supply.read_currents();
  (void)supply.read_currents();
  (void)supply.read_currents();
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(lab.units[0].requests().size(), 3u);
  EXPECT_EQ(lab.units[1].requests().size(), 3u);
  // Three paced requests: at least two gaps of 20 ms between them (a lower bound the pacing
  // guarantees; load can only make it longer).
  EXPECT_GE(elapsed, std::chrono::milliseconds(40));
  supply.deactivate();
}

// A device left driving current (a previous run died): activate() ramps
// it down from what it measures and turns the output off before it touches the relay.
TEST(ModbusSupply, ActivationRampsDownALiveOutputBeforeTouchingTheRelay) {
  RidenLab lab;
  auto& x = lab.units[0];
  x.set_holding(1, 9, 1000);  // 1 A
  x.set_holding(1, 18, 1);
  x.set_holding(1, 11, 1000);
  ModbusCoilSupply supply(lab.config());
  supply.activate();
  std::vector<int> iset;
  long off_at = -1;
  for (const auto& r : x.requests()) {
    if (r.values.empty()) continue;
    if (r.address == 9) iset.push_back(r.values[0]);
    if (r.address == 18 && r.values[0] == 0 && off_at < 0) off_at = r.sequence;
  }
  ASSERT_GE(off_at, 0) << "x output turned off";
  for (const auto& r : lab.relay.requests()) {
    if (r.values.empty() || r.address != 0) continue;
    EXPECT_GT(r.sequence, off_at) << "relay switched with the output on";
  }
  ASSERT_GE(iset.size(), 5u) << "ramped, not dropped: 1 A at 0.1 A per step";
  EXPECT_EQ(iset.front(), 900);
  EXPECT_EQ(iset.back(), 0);
  EXPECT_TRUE(std::is_sorted(iset.rbegin(), iset.rend()));
  EXPECT_EQ(x.holding(1, 18), 1) << "outputs on at zero current after activation";
  EXPECT_EQ(x.holding(1, 9), 0);
}

// The guardian's case: helmcal died mid-sweep, a new driver connects to three RD6006 still driving
// 1.2, 0.4 and 0.8 A with the x relay reversed, and deactivates. It must ramp each unit down from
// what it measures (not cut it, not start from zero), leave every I-SET at 0 and every output off,
// and never write a relay: it does not know which way they stand, and it need not.
TEST(ModbusSupply, AFreshDriverRampsALiveOutputDownWithoutTouchingTheRelays) {
  RidenLab lab;  // three units, each on its own link, and the relay board: as a guardian finds them
  const int amps_ma[3] = {1200, 400, 800};
  for (int i = 0; i < 3; ++i) {
    lab.units[i].set_holding(1, 9, amps_ma[i]);
    lab.units[i].set_holding(1, 11, amps_ma[i]);
    lab.units[i].set_holding(1, 18, 1);
  }
  lab.relay.set_coil(1, 0, true);  // x reversed
  ModbusCoilSupply supply(lab.config());
  supply.configure();
  for (auto& unit : lab.units) unit.clear_requests();
  lab.relay.clear_requests();
  supply.deactivate();
  for (const auto& r : lab.relay.requests()) EXPECT_TRUE(r.values.empty()) << "a relay was written";
  std::vector<int> iset_x;
  for (const auto& r : lab.units[0].requests()) {
    if (!r.values.empty() && r.address == 9) iset_x.push_back(r.values[0]);
  }
  ASSERT_GE(iset_x.size(), 5u) << "ramped, not cut: 1.2 A at 0.1 A per step";
  EXPECT_EQ(iset_x.front(), 1100);
  EXPECT_TRUE(std::is_sorted(iset_x.rbegin(), iset_x.rend()));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(lab.units[i].holding(1, 9), 0) << "unit " << i << " I-SET";
    EXPECT_EQ(lab.units[i].holding(1, 18), 0) << "unit " << i << " output";
  }
  EXPECT_TRUE(lab.relay.coil(1, 0)) << "the x relay was switched";
}

TEST(ModbusSupply, UnipolarMapWithoutPolarityRefusesNegativeCurrents) {
  testing::ModbusTestServer server({1, 2, 3, 4});
  auto c = parse_supply_config(
      YAML::Load("register_map: " + testing::preset_path("riden-rd6006.yaml") +
                 "\nlink: {type: tcp, host: 127.0.0.1, port: " + std::to_string(server.port()) +
                 "}\nchannels: {y: {polarity: null}}"),
      "lab.yaml");
  ModbusCoilSupply supply(c);
  try {
    supply.set_currents({0.0, -0.1, 0.0});
    FAIL() << "negative current accepted";
  } catch (const LimitError& e) {
    EXPECT_NE(std::string(e.what()).find("no polarity register"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(server.requests().empty());
}

}  // namespace
}  // namespace helmcal::hardware

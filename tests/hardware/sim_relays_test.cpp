// The simulated supply with polarity relays (simulation.supply.polarity: relays): unipolar
// channels, a reversing relay per axis on a Modbus coil, and the simulator's own count of relays
// switched under current. Then the Modbus driver through presets/simulated-supply-relays.yaml,
// and a careless client that switches a relay with current flowing, which the count must catch.
#include <gtest/gtest.h>
#include <modbus/modbus.h>

#include "common/clock.hpp"
#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/modbus/modbus_coil_supply.hpp"
#include "hardware/sim/sim_supply.hpp"
#include "modbus_sim_fixture.hpp"
#include "support/eventually.hpp"
#include "tests/hardware/fast_world.hpp"

namespace helmcal::sim {
namespace {

using namespace std::chrono_literals;


SimSupplyConfig relay_supply() {
  SimSupplyConfig c;
  c.polarity = SimSupplyConfig::Polarity::relays;
  c.slew_a_per_s = 0;  // instant: the relay logic is under test
  c.readback_noise_a = 0;
  return c;
}

TEST(SimRelays, ABipolarSupplyHasNoCoils) {
  ManualClock clock;
  World world(fast_world(), clock);
  SimSupply supply(world, SimSupplyConfig{});
  EXPECT_EQ(supply.coil_count(), 0);
  EXPECT_FALSE(supply.check_write(0, static_cast<std::uint16_t>(-5000)).has_value()) << "bipolar takes a negative setpoint";
}

TEST(SimRelays, UnipolarChannelsRefuseNegativeSetpoints) {
  ManualClock clock;
  World world(fast_world(), clock);
  SimSupply supply(world, relay_supply());
  EXPECT_EQ(supply.coil_count(), 3);
  const auto why = supply.check_write(1, static_cast<std::uint16_t>(static_cast<std::int16_t>(-5000)));
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("polarity relay (coil 1)"), std::string::npos) << *why;
  EXPECT_FALSE(supply.check_write(1, 5000).has_value());
  supply.set_setpoint_a(Vec3(-0.5, 0.25, 0.0));  // the simulation's own hand clamps the same way
  EXPECT_EQ(supply.setpoint_a(), Vec3(0.0, 0.25, 0.0));
}

TEST(SimRelays, AReversedRelayReversesTheCoilCurrentAndTheReadbackStaysAMagnitude) {
  ManualClock clock;
  World world(fast_world(), clock);
  SimSupply supply(world, relay_supply());
  supply.write_coil(0, true);  // at zero current: not under current
  supply.write_holding(0, 10000);  // 1 A
  supply.set_outputs(true);
  clock.advance(20ms);
  EXPECT_NEAR(supply.output_a()(0), -1.0, 1e-9);  // catches the device up to the clock first
  EXPECT_NEAR(world.coil_current_a()(0), -1.0, 1e-3) << "relay energised = reversed";
  EXPECT_NEAR(supply.measured_a()(0), 1.0, 1e-3) << "the supply measures the magnitude at its terminals";
  EXPECT_EQ(supply.coils(), (std::array<bool, 3>{true, false, false}));
  const auto c = supply.relay_counts();
  EXPECT_EQ(c.switches, 1);
  EXPECT_EQ(c.under_current, 0);
}

TEST(SimRelays, ASwitchWithCurrentFlowingIsCountedAndOneAtRestIsNot) {
  ManualClock clock;
  World world(fast_world(), clock);
  SimSupply supply(world, relay_supply());
  supply.write_holding(2, 5000);  // 0.5 A
  supply.set_outputs(true);
  clock.advance(20ms);
  supply.write_coil(2, true);  // 0.5 A flowing
  supply.write_coil(2, true);  // no change: no switch
  auto c = supply.relay_counts();
  EXPECT_EQ(c.switches, 1);
  EXPECT_EQ(c.under_current, 1);
  // Outputs off, but the coil's L/R keeps current flowing for a moment: still under current.
  supply.set_outputs(false);
  supply.write_coil(2, false);
  EXPECT_EQ(supply.relay_counts().under_current, 2) << "switched before the coil current decayed";
  clock.advance(50ms);  // 50 L/R
  supply.write_coil(2, true);
  c = supply.relay_counts();
  EXPECT_EQ(c.switches, 3);
  EXPECT_EQ(c.under_current, 2) << "at rest: no arc";
}

TEST(SimRelays, ConfigParsesPolarityAndRefusesOtherWords) {
  const auto c = parse_sim_supply_config(YAML::Load("{polarity: relays, relay_threshold_a: 0.02}"), "lab.yaml");
  EXPECT_EQ(c.polarity, SimSupplyConfig::Polarity::relays);
  EXPECT_DOUBLE_EQ(c.relay_threshold_a, 0.02);
  EXPECT_EQ(parse_sim_supply_config(YAML::Load("{}"), "lab.yaml").polarity, SimSupplyConfig::Polarity::bipolar);
  EXPECT_THROW(parse_sim_supply_config(YAML::Load("{polarity: reversing}"), "lab.yaml"), InputError);
}

// The driver through the shipped relay map, over loopback TCP: every sign change goes through
// zero with the outputs off, so the simulator counts switches and none under current.
TEST(SimRelays, TheDriverFlipsPolarityOnlyAtRest) {
  testing::SimSupplyRig rig(relay_supply());
  const auto config = testing::sim_supply_config(
      rig.server.port(), "register_map: " + testing::preset_path("simulated-supply-relays.yaml"));
  hardware::ModbusCoilSupply supply(config);
  supply.configure();
  supply.activate();
  for (const Vec3& target : {Vec3(0.5, -0.25, 1.0), Vec3(-0.5, 0.25, -1.0), Vec3(0.3, -0.3, 0.0)}) {
    supply.set_currents(target);
    EXPECT_LT((rig.world.coil_current_a() - target).cwiseAbs().maxCoeff(), 0.005)
        << rig.world.coil_current_a().transpose() << " for " << target.transpose();
    EXPECT_LT((supply.read_currents() - target).cwiseAbs().maxCoeff(), 0.005);
  }
  supply.deactivate();
  const auto c = rig.supply.relay_counts();
  EXPECT_EQ(c.switches, 6) << "x, y, z reversed, back, reversed again (x, y)";  // z stays at rest at 0 A
  EXPECT_EQ(c.under_current, 0);
}

// The coils take time to discharge: a reading within the readback tolerance of zero is not yet
// zero. Here the relay board counts anything over 4 mA as a switch under current, under the
// driver's 5 mA tolerance, so a driver that switched as soon as its reading was "within
// tolerance" would be caught on most flips.
TEST(SimRelays, TheDriverWaitsForTheCoilToDischargeBeforeSwitching) {
  SimSupplyConfig slow = relay_supply();
  slow.relay_threshold_a = 0.004;
  testing::SimSupplyRig rig(slow, /*tau_s=*/0.02);  // L/R 20 ms: the last milliamps drain while the driver polls
  const auto config = testing::sim_supply_config(
      rig.server.port(), "register_map: " + testing::preset_path("simulated-supply-relays.yaml"));
  ASSERT_DOUBLE_EQ(config.limits.readback_tolerance_a, 0.005);
  hardware::ModbusCoilSupply supply(config);
  supply.configure();
  supply.activate();
  for (int k = 0; k < 6; ++k) {
    const double sign = k % 2 == 0 ? -1.0 : 1.0;
    supply.set_currents(Vec3(0.2 * sign, -0.2 * sign, 0.2 * sign));
  }
  supply.deactivate();
  const auto c = rig.supply.relay_counts();
  EXPECT_EQ(c.switches, 17) << "x and z at the first change (y stays normal), then all three at each of five";
  EXPECT_EQ(c.under_current, 0);
}

// A client that switches a relay under current (what the driver must never do) is caught.
TEST(SimRelays, ARawCoilWriteUnderCurrentIsCaught) {
  testing::SimSupplyRig rig(relay_supply());
  rig.supply.write_holding(1, 8000);
  rig.supply.set_outputs(true);
  ASSERT_TRUE(helmcal::testing::eventually([&] { return std::abs(rig.supply.output_a()(1) - 0.8) < 1e-9; }));
  modbus_t* ctx = modbus_new_tcp("127.0.0.1", rig.server.port());
  ASSERT_NE(ctx, nullptr);
  modbus_set_slave(ctx, 1);
  ASSERT_EQ(modbus_connect(ctx), 0);
  EXPECT_EQ(modbus_write_bit(ctx, 1, 1), 1);
  std::uint8_t bits[3] = {9, 9, 9};
  EXPECT_EQ(modbus_read_bits(ctx, 0, 3, bits), 3);
  EXPECT_EQ(bits[1], 1);
  EXPECT_EQ(modbus_write_bit(ctx, 3, 1), -1) << "no fourth relay";
  modbus_close(ctx);
  modbus_free(ctx);
  EXPECT_EQ(rig.supply.relay_counts().under_current, 1);
  EXPECT_NEAR(rig.world.drive_current_a()(1), -0.8, 1e-9);
}

// The relay click test's one write: a polarity relay at rest (zero current, output off), through
// the driver; with the outputs on it is refused before anything is written.
TEST(SimRelays, ARelayIsClickedOnlyAtRest) {
  testing::SimSupplyRig rig(relay_supply());
  const auto config = testing::sim_supply_config(
      rig.server.port(), "register_map: " + testing::preset_path("simulated-supply-relays.yaml"));
  hardware::ModbusCoilSupply supply(config);
  supply.configure();
  const auto relays = supply.polarity_relays();
  ASSERT_EQ(relays.size(), 3u);
  EXPECT_EQ(relays[1].channel, "y");
  EXPECT_NE(relays[1].where.find("coil 1"), std::string::npos) << relays[1].where;
  supply.set_relay_at_rest(1, true);
  supply.set_relay_at_rest(1, false);
  EXPECT_EQ(rig.supply.relay_counts().switches, 2);
  supply.activate();
  supply.set_currents(Vec3(0.0, 0.5, 0.0));
  EXPECT_THROW(supply.set_relay_at_rest(1, true), hardware::LimitError);
  supply.deactivate();
  EXPECT_EQ(rig.supply.relay_counts().switches, 2) << "refused under current: nothing written";
  EXPECT_EQ(rig.supply.relay_counts().under_current, 0);
}

}  // namespace
}  // namespace helmcal::sim

// The simulated supply on its own: device-side slew, trips, watchdog, register semantics.
#include <gtest/gtest.h>

#include "common/clock.hpp"
#include "common/error.hpp"
#include "hardware/sim/sim_supply.hpp"
#include "tests/hardware/fast_world.hpp"

namespace helmcal::sim {
namespace {

using namespace std::chrono_literals;

// Time is a ManualClock's: the device's 2 ms ticks run as the test advances it, so each check is
// of an exact moment, not of whatever a sleep happened to last on a loaded machine.

TEST(SimSupply, OutputSlewsTowardTheSetpointAndDrivesTheWorld) {
  ManualClock clock;
  World world(fast_world(), clock);
  SimSupplyConfig c;
  c.slew_a_per_s = 5.0;  // 1 A takes 200 ms
  SimSupply supply(world, c);
  const Vec3 target(1.0, -0.5, 0.0);
  supply.set_setpoint_a(target);
  clock.advance(20ms);
  EXPECT_EQ(supply.output_a(), Vec3::Zero()) << "outputs off: nothing driven";
  supply.set_outputs(true);
  clock.advance(20ms);
  EXPECT_NEAR(supply.output_a()(0), 0.1, 1e-9) << "the device slews 5 A/s, it does not jump";
  EXPECT_NEAR(supply.output_a()(1), -0.1, 1e-9);
  clock.advance(160ms);
  EXPECT_NEAR(supply.output_a()(0), 0.9, 1e-9) << "still slewing after 180 ms";
  EXPECT_NEAR(supply.output_a()(1), -0.5, 1e-9) << "y got there after 100 ms";
  clock.advance(20ms);
  EXPECT_TRUE(supply.output_a().isApprox(target)) << supply.output_a().transpose();
  clock.advance(20ms);  // 20 L/R time constants
  EXPECT_LT((world.coil_current_a() - target).norm(), 1e-3);
  supply.set_outputs(false);
  clock.advance(100ms);
  EXPECT_NEAR(supply.output_a()(0), 0.5, 1e-9) << "it slews down too";
  EXPECT_NEAR(world.drive_current_a()(0), 0.5, 1e-9);
  clock.advance(100ms);
  EXPECT_EQ(supply.output_a(), Vec3::Zero());
  EXPECT_EQ(world.drive_current_a().norm(), 0.0);
}

TEST(SimSupply, RegistersFollowTheIssueMap) {
  ManualClock clock;
  World world(fast_world(), clock);
  SimSupplyConfig c;
  c.slew_a_per_s = 0;
  c.readback_noise_a = 0;
  c.coil_resistance_ohm = 2.0;
  SimSupply supply(world, c);
  supply.write_holding(0, 5000);                                 // 0.5 A
  supply.write_holding(1, static_cast<std::uint16_t>(-2500));    // -0.25 A
  supply.write_holding(4, 300);
  supply.write_holding(3, 1);
  const auto h = supply.holding_registers();
  EXPECT_EQ(h[0], 5000);
  EXPECT_EQ(static_cast<std::int16_t>(h[1]), -2500);
  EXPECT_EQ(h[3], 1);
  EXPECT_EQ(h[4], 300);
  clock.advance(20ms);  // the coils settle to well within a count (L/R = 1 ms)
  const auto in = supply.input_registers();
  EXPECT_EQ(in[0], 5000);
  EXPECT_EQ(static_cast<std::int16_t>(in[1]), -2500);
  EXPECT_EQ(in[3], 1000) << "mV = 2 ohm * I";
  EXPECT_EQ(static_cast<std::int16_t>(in[4]), -500);
  EXPECT_EQ(in[6], 0);
  EXPECT_FALSE(supply.check_write(0, 30000)) << "3.0 A is within a 3.0 A supply";
  EXPECT_TRUE(supply.check_write(0, 31000));
  EXPECT_TRUE(supply.check_write(3, 2));
  EXPECT_TRUE(supply.check_write(7, 0));
}

TEST(SimSupply, OverCurrentTrips) {
  ManualClock clock;
  World world(fast_world(), clock);
  SimSupplyConfig c;
  c.slew_a_per_s = 0;
  c.trip_current_a = 0.5;
  SimSupply supply(world, c);
  supply.set_setpoint_a({0.8, 0, 0});
  supply.set_outputs(true);
  clock.advance(c.tick);
  EXPECT_NE(supply.status_bits() & 1u, 0u) << "trips at the first tick beyond 0.5 A";
  EXPECT_FALSE(supply.outputs_on());
  EXPECT_EQ(supply.setpoint_a(), Vec3::Zero());
  EXPECT_EQ(world.drive_current_a(), Vec3::Zero());
  supply.set_setpoint_a({0.2, 0, 0});
  supply.set_outputs(true);  // re-enabling acknowledges the trip
  EXPECT_EQ(supply.status_bits(), 0);
  EXPECT_TRUE(supply.outputs_on());
  clock.advance(10 * c.tick);
  EXPECT_TRUE(supply.outputs_on()) << "0.2 A is within the trip current";
}

TEST(SimSupply, WatchdogExpiresWithoutRequestsAndNotWithThem) {
  ManualClock clock;
  World world(fast_world(), clock);
  SimSupplyConfig c;
  c.slew_a_per_s = 0;
  SimSupply supply(world, c);
  supply.write_holding(4, 60);
  supply.set_setpoint_a({0.3, 0.3, 0.3});
  supply.set_outputs(true);
  for (int i = 0; i < 20; ++i) {  // a client polling every 10 ms for 200 ms keeps it alive
    clock.advance(10ms);
    supply.touch();
  }
  EXPECT_TRUE(supply.outputs_on());
  clock.advance(60ms);
  EXPECT_TRUE(supply.outputs_on()) << "60 ms of silence is within the timeout";
  clock.advance(c.tick);
  EXPECT_FALSE(supply.outputs_on()) << "expires at the first tick past 60 ms";
  EXPECT_NE(supply.status_bits() & (1u << SimSupply::kWatchdogExpired), 0u);
  EXPECT_EQ(supply.setpoint_a(), Vec3::Zero());
  clock.advance(20ms);
  EXPECT_LT(world.coil_current_a().norm(), 1e-3);
}

TEST(SimSupply, IdleForAnHourCostsNothingAndKeepsTheTickGrid) {
  ManualClock clock;
  World world(fast_world(), clock);
  SimSupplyConfig c;
  c.slew_a_per_s = 5.0;
  SimSupply supply(world, c);
  clock.advance(std::chrono::hours(1) + 1ms);  // idle: skipped at once, not 1.8 million ticks
  supply.set_setpoint_a({1.0, 0, 0});
  supply.set_outputs(true);
  clock.advance(1ms);  // the next tick is due 2 ms after the last whole one
  EXPECT_NEAR(supply.output_a()(0), 0.01, 1e-9) << "one tick of 5 A/s * 2 ms";
}

TEST(SimSupply, TripNamesEachFaultBit) {
  World world(fast_world());
  SimSupply supply(world, SimSupplyConfig{});
  supply.set_outputs(true);
  supply.trip(SimSupply::kInterlockOpen);
  EXPECT_EQ(supply.status_bits(), 1u << 2);
  EXPECT_FALSE(supply.outputs_on());
  supply.trip(SimSupply::kOverTemperature);
  EXPECT_EQ(supply.status_bits(), (1u << 2) | (1u << 1));
  supply.clear_faults();
  EXPECT_EQ(supply.status_bits(), 0);
}

TEST(SimSupply, ConfigParsesAndRefusesBadValues) {
  const auto c = parse_sim_supply_config(YAML::Load("max_current_a: 2.5\nslew_a_per_s: 10\nseed: 42"), "sim.yaml");
  EXPECT_DOUBLE_EQ(c.max_current_a, 2.5);
  EXPECT_DOUBLE_EQ(c.slew_a_per_s, 10);
  EXPECT_EQ(c.seed, 42u);
  EXPECT_DOUBLE_EQ(parse_sim_supply_config(YAML::Node(), "sim.yaml").max_current_a, SimSupplyConfig{}.max_current_a);
  try {
    parse_sim_supply_config(YAML::Load("max_current_a: 5"), "sim.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.yaml:1:16"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("int16 at 0.1 mA"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_sim_supply_config(YAML::Load("slew: 1"), "sim.yaml"), InputError);
}

}  // namespace
}  // namespace helmcal::sim

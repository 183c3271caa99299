// The simulated supply on its own: device-side slew, trips, watchdog, register semantics.
#include <gtest/gtest.h>

#include <thread>

#include "common/error.hpp"
#include "hardware/sim/sim_supply.hpp"

namespace helmcal::sim {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

WorldConfig fast_world() {
  WorldConfig w;
  w.coil_time_constant_s = 0.001;
  return w;
}

template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds within = 3000ms) {
  const auto deadline = Clock::now() + within;
  while (Clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return pred();
}

TEST(SimSupply, OutputSlewsTowardTheSetpointAndDrivesTheWorld) {
  World world(fast_world());
  SimSupplyConfig c;
  c.slew_a_per_s = 5.0;  // 1 A takes 200 ms
  SimSupply supply(world, c);
  supply.set_setpoint_a({1.0, -0.5, 0.0});
  EXPECT_EQ(supply.output_a(), Vec3::Zero()) << "outputs off: nothing driven";
  supply.set_outputs(true);
  std::this_thread::sleep_for(20ms);
  EXPECT_LT(supply.output_a()(0), 0.9) << "the device slews, it does not jump";
  EXPECT_TRUE(eventually([&] { return supply.output_a().isApprox(Vec3(1.0, -0.5, 0.0)); }));
  EXPECT_TRUE(eventually([&] { return (world.coil_current_a() - Vec3(1.0, -0.5, 0.0)).norm() < 1e-3; }));
  supply.set_outputs(false);
  EXPECT_TRUE(eventually([&] { return world.drive_current_a().norm() == 0.0; }));
}

TEST(SimSupply, RegistersFollowTheIssueMap) {
  World world(fast_world());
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
  EXPECT_TRUE(eventually([&] {
    const auto in = supply.input_registers();
    return in[0] == 5000 && static_cast<std::int16_t>(in[1]) == -2500 && in[3] == 1000 &&
           static_cast<std::int16_t>(in[4]) == -500 && in[6] == 0;  // mV = 2 ohm * I
  }));
  EXPECT_FALSE(supply.check_write(0, 30000)) << "3.0 A is within a 3.0 A supply";
  EXPECT_TRUE(supply.check_write(0, 31000));
  EXPECT_TRUE(supply.check_write(3, 2));
  EXPECT_TRUE(supply.check_write(7, 0));
}

TEST(SimSupply, OverCurrentTrips) {
  World world(fast_world());
  SimSupplyConfig c;
  c.slew_a_per_s = 0;
  c.trip_current_a = 0.5;
  SimSupply supply(world, c);
  supply.set_setpoint_a({0.8, 0, 0});
  supply.set_outputs(true);
  EXPECT_TRUE(eventually([&] { return (supply.status_bits() & 1u) != 0; }));
  EXPECT_FALSE(supply.outputs_on());
  EXPECT_EQ(supply.setpoint_a(), Vec3::Zero());
  supply.set_setpoint_a({0.2, 0, 0});
  supply.set_outputs(true);  // re-enabling acknowledges the trip
  EXPECT_EQ(supply.status_bits(), 0);
  EXPECT_TRUE(supply.outputs_on());
}

TEST(SimSupply, WatchdogExpiresWithoutRequestsAndNotWithThem) {
  World world(fast_world());
  SimSupplyConfig c;
  c.slew_a_per_s = 0;
  SimSupply supply(world, c);
  supply.write_holding(4, 60);
  supply.set_setpoint_a({0.3, 0.3, 0.3});
  supply.set_outputs(true);
  const auto until = Clock::now() + 200ms;
  while (Clock::now() < until) {  // a client polling every 10 ms keeps it alive
    supply.touch();
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(supply.outputs_on());
  EXPECT_TRUE(eventually([&] { return !supply.outputs_on(); }, 2000ms));
  EXPECT_NE(supply.status_bits() & (1u << SimSupply::kWatchdogExpired), 0u);
  EXPECT_EQ(supply.setpoint_a(), Vec3::Zero());
  EXPECT_TRUE(eventually([&] { return world.coil_current_a().norm() < 1e-3; }));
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

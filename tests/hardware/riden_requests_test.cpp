// What a point costs each Riden unit's link, counted where the simulated units receive it, and the
// status that comes with the readback: one setpoint write and one read of holding 11..16 (I-OUT to
// the protection register) per unit, the links at once; a protection trip named before any output
// is switched on again; and, where the map has no block reads, the status read after the error.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include <yaml-cpp/yaml.h>

#include "hardware/hardware_error.hpp"
#include "hardware/lab_config.hpp"
#include "hardware/modbus/modbus_coil_supply.hpp"
#include "hardware/modbus/read_plan.hpp"
#include "hardware/sim/simulated_lab.hpp"

namespace helmcal::riden_requests {

using hardware::Vec3;

const std::string kRidenLab = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-riden.yaml";

// Requests each link of the simulated lab received so far: x, y, z, then the relay board.
std::array<std::uint64_t, 4> received(sim::SimulatedLab& lab) {
  std::array<std::uint64_t, 4> n{};
  for (int l = 0; l < 4; ++l) n[static_cast<std::size_t>(l)] = lab.per_axis_supply().stats(l).requests;
  return n;
}

TEST(RidenReadPlan, EachUnitsReadbackAndProtectionAreOneRead) {
  const auto config = hardware::load_lab_config(kRidenLab);
  const hardware::ReadPlan plan = hardware::read_plan(hardware::resolve_registers(config.supply));
  ASSERT_EQ(plan.blocks.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const hardware::ReadBlock& b = plan.blocks[static_cast<std::size_t>(plan.block_of[static_cast<std::size_t>(i)])];
    EXPECT_EQ(b.start.link, std::string(1, "xyz"[i]));
    EXPECT_EQ(b.start.address, 11) << "I-OUT";
    EXPECT_EQ(b.count, 6) << "11..16: I-OUT to the protection register";
    EXPECT_EQ(b.readbacks, std::vector<int>{i});
    EXPECT_EQ(b.statuses, std::vector<int>{i});
  }
  EXPECT_TRUE(plan.separate_statuses.empty());

  auto separate = config.supply;
  separate.block_reads = false;
  const hardware::ReadPlan one_by_one = hardware::read_plan(hardware::resolve_registers(separate));
  ASSERT_EQ(one_by_one.blocks.size(), 3u);
  for (const auto& b : one_by_one.blocks) {
    EXPECT_EQ(b.count, 1);
    EXPECT_TRUE(b.statuses.empty());
  }
  EXPECT_EQ(one_by_one.separate_statuses.size(), 3u);
}

TEST(RidenReadPlan, TheSimulatedSupplyIsReadInOneBlock) {
  const auto config = hardware::load_lab_config(std::string(HELMCAL_SOURCE_DIR) + "/config/simulated.yaml");
  const hardware::ReadPlan plan = hardware::read_plan(hardware::resolve_registers(config.supply));
  ASSERT_EQ(plan.blocks.size(), 1u);
  EXPECT_EQ(plan.blocks[0].start.address, 0);
  EXPECT_EQ(plan.blocks[0].count, 7) << "input 0..6: the three readbacks and the status";
  EXPECT_EQ(plan.blocks[0].readbacks, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(plan.blocks[0].statuses.size(), 1u);
}

// Paced at 8 requests per second as the preset has it: a move larger than one 20 ms ramp step at
// the slew limit (0.4 A at 20 A/s) is still one write, since the link cannot take the next sooner
// than 125 ms, which allows 2.5 A.
TEST(RidenRequests, APointCostsEachUnitOneSetpointAndOneRead) {
  sim::SimulatedLab lab(hardware::load_lab_config(kRidenLab));
  lab.start();
  hardware::ModbusCoilSupply supply(lab.lab_config().supply);
  supply.activate();
  supply.set_currents({0.5, 0.3, 0.2});
  const auto before = received(lab);
  std::array<long, 3> writes{};
  for (int i = 0; i < 3; ++i) writes[static_cast<std::size_t>(i)] = lab.per_axis_supply().unit(i).writes();

  const Vec3 target(1.5, 1.0, 1.2);
  supply.set_currents(target);
  const Vec3 settled = supply.settled_currents();
  const auto after = received(lab);
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(after[static_cast<std::size_t>(l)] - before[static_cast<std::size_t>(l)], 2u)
        << "link " << "xyz"[l] << ": one I-SET write and one read of 11..16";
    EXPECT_EQ(lab.per_axis_supply().unit(l).writes() - writes[static_cast<std::size_t>(l)], 1) << "xyz"[l];
    EXPECT_NEAR(lab.per_axis_supply().unit(l).i_set_a(), target(l), 1e-9);
  }
  EXPECT_EQ(after[3], before[3]) << "no relay changes";
  EXPECT_LT((settled - target).cwiseAbs().maxCoeff(), 0.01) << settled.transpose();
  EXPECT_EQ(received(lab), after) << "settled_currents makes no request";
  supply.deactivate();
}

// A trip between points: the next change finds it in the read that ends its ramp, and a polarity
// flip never switches the tripped unit's output on again (which would acknowledge the trip).
TEST(RidenRequests, ATripIsNamedAndNoOutputGoesOnAgain) {
  sim::SimulatedLab lab(hardware::load_lab_config(kRidenLab));
  lab.start();
  hardware::LabConfig c = lab.lab_config();
  for (auto& [name, link] : c.supply.links) link.max_requests_per_s = 0;  // pacing is not under test here
  hardware::ModbusCoilSupply supply(c.supply);
  supply.activate();
  supply.set_currents({0.5, 0.3, 0.2});

  lab.per_axis_supply().unit(1).trip();
  try {
    supply.set_currents({0.5, -0.4, 0.2});  // y reverses: ramp to zero, off, relay, on
    FAIL() << "the trip went unnoticed";
  } catch (const hardware::HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("over-current protection"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(lab.per_axis_supply().unit(1).output_on()) << "the tripped output was switched on again";
  EXPECT_TRUE(lab.per_axis_supply().unit(1).protection_tripped()) << "the trip was acknowledged unseen";
  EXPECT_EQ(lab.relay_state().under_current, 0);
  supply.deactivate();
}

// Without block reads the readback of a tripped unit stays at zero: when it does not settle, the
// status registers are read and the error names the fault, not only the reading.
TEST(RidenRequests, WithoutBlockReadsTheStatusIsReadAfterTheError) {
  sim::SimulatedLab lab(hardware::load_lab_config(kRidenLab));
  lab.start();
  hardware::LabConfig c = lab.lab_config();
  for (auto& [name, link] : c.supply.links) link.max_requests_per_s = 0;
  c.supply.block_reads = false;
  c.supply.settle_timeout = std::chrono::milliseconds(200);
  hardware::ModbusCoilSupply supply(c.supply);
  supply.activate();
  supply.set_currents({0.5, 0.3, 0.2});
  lab.per_axis_supply().unit(2).trip();
  try {
    supply.set_currents({0.5, 0.3, 0.6});
    FAIL() << "the trip went unnoticed";
  } catch (const hardware::HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("over-current protection"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(lab.per_axis_supply().unit(2).output_on());
  supply.deactivate();
}

// Hardware in the loop: a command is the setpoint write and one read per unit, with no wait for
// the coils to settle (no second poll however far the readback still is); a trip since the last
// command is named by that read; a command that reverses a polarity takes set_currents' path.
TEST(RidenRequests, ACommandIsOneWriteAndOneReadPerUnitAndATripStillThrows) {
  sim::SimulatedLab lab(hardware::load_lab_config(kRidenLab));
  lab.start();
  hardware::ModbusCoilSupply supply(lab.lab_config().supply);
  supply.activate();
  supply.set_currents({0.5, 0.3, 0.2});
  const auto before = received(lab);
  const Vec3 target(0.6, 0.4, 0.3);
  const Clock::SteadyTime asked = real_clock().now();
  const hardware::CommandedCurrents commanded = supply.command_currents(target);
  const auto after = received(lab);
  ASSERT_TRUE(commanded.written.has_value()) << "a command says when its last write was answered";
  EXPECT_GE(*commanded.written, asked);
  EXPECT_LE(*commanded.written, real_clock().now());
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(after[static_cast<std::size_t>(l)] - before[static_cast<std::size_t>(l)], 2u)
        << "link " << "xyz"[l] << ": one I-SET write and one read of 11..16, no settle poll";
    EXPECT_NEAR(lab.per_axis_supply().unit(l).i_set_a(), target(l), 1e-9);
  }
  EXPECT_EQ(after[3], before[3]) << "no relay changes";

  const int flips_before = lab.relay_state().switches;
  // y reverses: the whole path, relay included, which settles and so tells no moment of its own
  EXPECT_FALSE(supply.command_currents({0.6, -0.4, 0.3}).written.has_value());
  EXPECT_GT(lab.relay_state().switches, flips_before);
  EXPECT_EQ(lab.relay_state().under_current, 0);

  lab.per_axis_supply().unit(0).trip();
  EXPECT_THROW((void)supply.command_currents({0.7, -0.4, 0.3}), hardware::HardwareError);
  supply.deactivate();
}

// On coils slow to follow (an L/R of 0.2 s), set_currents waits until the readback is within
// tolerance; a command returns the readback of the one read right after its write, the coils still
// on their way, and the supply has made no second poll.
TEST(RidenRequests, ACommandDoesNotWaitForTheCoilsToSettle) {
  const std::string path = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated.yaml";
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string fast = "coil_time_constant_s: 0.005";
  const auto at = text.find(fast);
  ASSERT_NE(at, std::string::npos) << "config/simulated.yaml's L/R line moved";
  text.replace(at, fast.size(), "coil_time_constant_s: 0.2");
  sim::SimulatedLab lab(hardware::parse_lab_config(YAML::Load(text), path));
  lab.start();
  hardware::LabConfig c = lab.lab_config();
  c.supply.limits.max_slew_a_per_s = 1000.0;  // one write per change: the slew is not under test here
  hardware::ModbusCoilSupply supply(c.supply);
  supply.activate();
  supply.set_currents({0.5, 0.5, 0.5});
  EXPECT_LT((supply.settled_currents() - Vec3(0.5, 0.5, 0.5)).cwiseAbs().maxCoeff(), c.supply.limits.readback_tolerance_a);
  const Vec3 read = supply.command_currents({1.0, 1.0, 1.0}).read_a;
  EXPECT_GT((Vec3(1.0, 1.0, 1.0) - read).minCoeff(), 0.2) << "the coils had settled: the command waited " << read.transpose();
  supply.deactivate();
}

}  // namespace helmcal::riden_requests

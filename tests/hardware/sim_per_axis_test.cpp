// The simulated lab with one Riden unit per axis and a relay board, each on its own link
// (simulation.supply.topology: per_axis, config/simulated-riden.yaml): the simulated RD6006 read
// against the public register documentation (sim_riden_unit.hpp cites it), the relay board, the
// lab handing out one endpoint per named link, Debian's mbpoll in RTU mode on each link, and the
// driver through presets/riden-rd6006.yaml exactly as a real Riden lab is driven.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "common/clock.hpp"
#include "common/error.hpp"
#include "hardware/lab_config.hpp"
#include "hardware/modbus/modbus_coil_supply.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/assembly/lab_with_operator.hpp"
#include "hardware/sim/sim_control_client.hpp"
#include "hardware/sim/sim_relay_board.hpp"
#include "hardware/sim/sim_riden_unit.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "support/shell.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sim {
namespace {

using helmcal::testing::mbpoll_rtu;
using helmcal::testing::have_program;

using namespace std::chrono_literals;

const std::string kRidenLab = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-riden.yaml";

WorldConfig still_world() {
  WorldConfig w;
  w.coil_time_constant_s = 0.001;
  w.earth_field_ut = Vec3::Zero();
  return w;
}

SimRidenConfig quiet_unit(int axis) {
  SimRidenConfig c;
  c.axis = axis;
  c.readback_noise_a = 0;
  return c;
}

TEST(SimRiden, ReadsAsTheRegisterDocumentSays) {
  ManualClock clock;
  World world(still_world(), clock);
  CoilWiring wiring(world, 0.01);
  SimRidenUnit unit(wiring, quiet_unit(1));
  auto r = unit.read_holding();
  ASSERT_EQ(r.size(), 120u);                         // registers 0..119 (Baldanos/rd6006 registers.md)
  EXPECT_EQ(r[SimRidenUnit::kModelId], 60062);       // an RD6006
  EXPECT_EQ(r[SimRidenUnit::kVSet], 2400);           // 24 V at 10 mV per count
  EXPECT_EQ(r[SimRidenUnit::kOutput], 0);            // off at power-up
  EXPECT_TRUE(unit.answers_function(3) && unit.answers_function(6) && unit.answers_function(16));
  EXPECT_FALSE(unit.answers_function(4)) << "no input registers are documented";
  EXPECT_FALSE(unit.answers_function(5)) << "no coils";

  unit.write_holding(SimRidenUnit::kISet, 1500);  // 1.5 A at 1 mA per count
  EXPECT_EQ(world.drive_current_a()(1), 0.0) << "the output is still off";
  unit.write_holding(SimRidenUnit::kOutput, 1);
  EXPECT_DOUBLE_EQ(world.drive_current_a()(1), 1.5);
  EXPECT_EQ(world.drive_current_a()(0), 0.0) << "unit y drives coil y only";
  clock.advance(20ms);  // 20 L/R time constants
  r = unit.read_holding();
  EXPECT_NEAR(r[SimRidenUnit::kIOut], 1500, 1);
  EXPECT_EQ(r[SimRidenUnit::kCvCc], 1) << "constant current: 1.5 A x 4 ohm is under V-SET";
  EXPECT_NEAR(r[SimRidenUnit::kVOut], 600, 1);  // 6 V
}

TEST(SimRiden, AVSetTooLowForTheCoilLimitsTheCurrentInConstantVoltage) {
  ManualClock clock;
  World world(still_world(), clock);
  CoilWiring wiring(world, 0.01);
  SimRidenConfig c = quiet_unit(0);
  c.v_set_v = 2.0;  // 2 V across 4 ohm: 0.5 A at most
  SimRidenUnit unit(wiring, c);
  unit.write_holding(SimRidenUnit::kISet, 1000);
  unit.write_holding(SimRidenUnit::kOutput, 1);
  EXPECT_DOUBLE_EQ(world.drive_current_a()(0), 0.5);
  EXPECT_EQ(unit.read_holding()[SimRidenUnit::kCvCc], 0) << "constant voltage";
}

TEST(SimRiden, RefusesWritesToReadingsAndBeyondItsRating) {
  ManualClock clock;
  World world(still_world(), clock);
  CoilWiring wiring(world, 0.01);
  SimRidenUnit unit(wiring, quiet_unit(0));
  EXPECT_TRUE(unit.check_write(SimRidenUnit::kModelId, 1));
  EXPECT_TRUE(unit.check_write(SimRidenUnit::kIOut, 1));
  EXPECT_TRUE(unit.check_write(SimRidenUnit::kISet, 6001)) << "an RD6006 sets at most 6 A";
  EXPECT_FALSE(unit.check_write(SimRidenUnit::kISet, 6000));
  EXPECT_TRUE(unit.check_write(SimRidenUnit::kOutput, 2));
  EXPECT_FALSE(unit.check_write(SimRidenUnit::kVSet, 1200));
}

// The danger of a Riden lab: an RD6012 on a port the RD6006 map expects. Its register 0 says so,
// and it counts 10 mA: the 1500 counts the RD6006 map writes for 1.5 A drive 15 A.
TEST(SimRiden, AnotherModelIdBringsItsOwnScale) {
  ManualClock clock;
  World world(still_world(), clock);
  CoilWiring wiring(world, 0.01);
  SimRidenUnit unit(wiring, quiet_unit(2));
  unit.set_model_id(60121);
  EXPECT_EQ(unit.read_holding()[SimRidenUnit::kModelId], 60121);
  EXPECT_EQ(riden_model(60121).name, "RD6012");
  EXPECT_FALSE(unit.check_write(SimRidenUnit::kISet, 1200)) << "12 A is within an RD6012's rating";
  unit.write_holding(SimRidenUnit::kVSet, 6000);  // 60 V, enough for 12 A in 4 ohm
  unit.write_holding(SimRidenUnit::kISet, 300);
  unit.write_holding(SimRidenUnit::kOutput, 1);
  EXPECT_DOUBLE_EQ(world.drive_current_a()(2), 3.0);
}

TEST(SimRelayBoard, ReversesItsCoilAndCountsASwitchUnderCurrent) {
  ManualClock clock;
  World world(still_world(), clock);
  CoilWiring wiring(world, 0.01);
  SimRidenUnit unit(wiring, quiet_unit(0));
  SimRelayBoard board(wiring);
  EXPECT_EQ(board.coil_count(), 8);
  EXPECT_TRUE(board.answers_function(5) && board.answers_function(15) && board.answers_function(1));
  EXPECT_FALSE(board.answers_function(3));
  board.write_coil(0, true);  // at zero current
  unit.write_holding(SimRidenUnit::kISet, 1000);
  unit.write_holding(SimRidenUnit::kOutput, 1);
  EXPECT_DOUBLE_EQ(world.drive_current_a()(0), -1.0) << "the relay reverses coil x";
  clock.advance(20ms);
  EXPECT_NEAR(unit.read_holding()[SimRidenUnit::kIOut], 1000, 1) << "the unit's meter reads the magnitude";
  board.write_coil(0, false);  // with 1 A flowing: the switch that welds contacts
  const RelayCounts c = wiring.relay_counts();
  EXPECT_EQ(c.switches, 2);
  EXPECT_EQ(c.under_current, 1);
  board.write_coil(5, true);  // an unwired relay switches and drives nothing
  EXPECT_TRUE(board.read_coils()[5]);
  EXPECT_EQ(wiring.relay_counts().switches, 2);
}


int first_value(const std::string& mbpoll_output) {
  std::smatch m;
  return std::regex_search(mbpoll_output, m, std::regex(R"(\[\d+\]:\s*(-?\d+))")) ? std::stoi(m[1]) : -1;
}

// The lab of config/simulated-riden.yaml: four links on four pseudo-terminals, each named in the
// endpoints and the lab config, each reached by mbpoll in RTU mode as a third-party client.
TEST(SimulatedPerAxisLab, EachUnitAndTheBoardAnswerOnTheirOwnRtuLink) {
  sim::SimulatedLab lab(hardware::load_lab_config(kRidenLab));
  lab.start();
  ASSERT_TRUE(lab.per_axis());
  const Endpoints e = lab.endpoints();
  EXPECT_TRUE(e.modbus.empty());
  ASSERT_EQ(e.modbus_links.size(), 4u);
  std::set<std::string> devices;
  for (const auto& [name, device] : e.modbus_links) {
    EXPECT_EQ(device.rfind("/dev/pts/", 0), 0u) << name << ": " << device;
    devices.insert(device);
  }
  EXPECT_EQ(devices.size(), 4u) << "one pseudo-terminal per link";
  const hardware::LabConfig c = lab.lab_config();
  for (const char* name : {"x", "y", "z", "relay"}) {
    EXPECT_EQ(hardware::link_config(c.supply, name).rtu.device, e.modbus_links.at(name)) << name;
  }
  EXPECT_THROW(lab.supply(), JobError) << "there is no single supply to hand out";

  if (!have_program("mbpoll")) GTEST_SKIP() << "mbpoll is not on PATH (Debian: apt-get install mbpoll)";
  test_support::RunResult shell;
  for (const char* name : {"x", "y", "z"}) {
    const std::string out = (shell = test_support::run_shell(mbpoll_rtu(e.modbus_links.at(name), "-t 4 -r 0"))).output;
    ASSERT_EQ(shell.exit_code, 0) << out;
    EXPECT_EQ(first_value(out), 60062) << name << ": " << out;
  }
  // The relay for y first (no current), then I-SET 0.8 A and the output on, on y's link only.
  std::string out = (shell = test_support::run_shell(mbpoll_rtu(e.modbus_links.at("relay"), "-t 0 -r 1") + " 1")).output;
  ASSERT_EQ(shell.exit_code, 0) << out;
  out = (shell = test_support::run_shell(mbpoll_rtu(e.modbus_links.at("y"), "-t 4 -r 9") + " 800")).output;
  ASSERT_EQ(shell.exit_code, 0) << out;
  out = (shell = test_support::run_shell(mbpoll_rtu(e.modbus_links.at("y"), "-t 4 -r 18") + " 1")).output;
  ASSERT_EQ(shell.exit_code, 0) << out;
  const SimSupplyState s = lab.supply_state();
  EXPECT_TRUE(s.outputs_on);
  EXPECT_NEAR(s.setpoint_a(1), 0.8, 1e-9);
  EXPECT_EQ(s.setpoint_a(0), 0.0);
  EXPECT_EQ(s.setpoint_a(2), 0.0);
  EXPECT_NEAR(s.output_a(1), -0.8, 1e-9) << "reversed by the relay";
  EXPECT_EQ(lab.relay_state().under_current, 0);
  // Input registers are not the Riden's: exception, over RTU too.
  out = (shell = test_support::run_shell(mbpoll_rtu(e.modbus_links.at("x"), "-t 3 -r 0"))).output;
  EXPECT_NE(shell.exit_code, 0) << out;
}

// The driver as a Riden lab runs it: presets/riden-rd6006.yaml on links x, y, z and relay, the
// model id checked, a negative current through the relay, each unit written on its own link.
TEST(SimulatedPerAxisLab, TheRidenPresetDrivesEachUnitOnItsOwnLink) {
  sim::SimulatedLab lab(hardware::load_lab_config(kRidenLab));
  lab.start();
  hardware::LabConfig c = lab.lab_config();
  for (auto& [name, link] : c.supply.links) link.max_requests_per_s = 0;  // pacing is not under test here
  hardware::ModbusCoilSupply supply(c.supply);
  supply.activate();
  supply.set_currents({0.5, -0.3, 0.2});
  const SimSupplyState s = lab.supply_state();
  EXPECT_NEAR(s.setpoint_a(0), 0.5, 1e-9);
  EXPECT_NEAR(s.setpoint_a(1), 0.3, 1e-9) << "a magnitude: the relay gives the sign";
  EXPECT_NEAR(s.output_a(1), -0.3, 1e-9);
  const Vec3 rb = supply.read_currents();
  EXPECT_NEAR(rb(1), -0.3, 0.01);
  // Flipping y zeroes y alone: x and z have their own output enable (register 18 of their unit).
  supply.set_currents({0.5, 0.3, 0.2});
  EXPECT_NEAR(lab.per_axis_supply().unit(0).i_set_a(), 0.5, 1e-9);
  EXPECT_EQ(lab.relay_state().switches, 2);
  EXPECT_EQ(lab.relay_state().under_current, 0);
  const long x_writes = lab.per_axis_supply().unit(0).writes();
  const long z_writes = lab.per_axis_supply().unit(2).writes();
  supply.set_currents({0.5, -0.3, 0.2});
  EXPECT_EQ(lab.per_axis_supply().unit(0).writes(), x_writes) << "a flip of y must leave x alone";
  EXPECT_EQ(lab.per_axis_supply().unit(2).writes(), z_writes) << "a flip of y must leave z alone";
  supply.deactivate();
  EXPECT_FALSE(lab.supply_state().outputs_on);
  EXPECT_EQ(lab.supply_state().setpoint_a, Vec3::Zero());
}

TEST(SimulatedPerAxisLab, AMapTheUnitsCannotServeIsRefused) {
  auto config = hardware::load_lab_config(std::string(HELMCAL_SOURCE_DIR) + "/config/simulated.yaml");
  config.simulation = YAML::Clone(config.simulation);
  config.simulation["supply"]["topology"] = "per_axis";
  for (const char* key : {"max_current_a", "slew_a_per_s", "trip_current_a"}) config.simulation["supply"].remove(key);
  try {
    sim::check_simulated_lab(config);
    FAIL() << "one link for three units accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("channels x and y are both on link 'default'"), std::string::npos) << e.what();
  }
  auto riden = hardware::load_lab_config(kRidenLab);
  riden.simulation = YAML::Clone(riden.simulation);
  riden.simulation["supply"]["slew_a_per_s"] = 5;
  try {
    sim::check_simulated_lab(riden);
    FAIL() << "a slew for a Riden unit accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.supply.slew_a_per_s is not a setting of the per_axis units"),
              std::string::npos)
        << e.what();
  }
}

// `helmcal simulate --write-config` for this lab: the written file, read by another process,
// reaches each unit on its own link although the links come from the preset.
TEST(SimulatedPerAxisLab, TheWrittenConfigAndEndpointsNameEveryLink) {
  sim::SimulatedLab lab(hardware::load_lab_config(kRidenLab));
  lab.start();
  const helmcal::test_support::TempDir scratch("peraxis");
  const auto& dir = scratch.path();
  lab.write_lab_config((dir / "lab.yaml").string());
  lab.write_endpoints_json((dir / "endpoints.json").string());
  const auto written = hardware::load_lab_config((dir / "lab.yaml").string());
  const auto j = nlohmann::json::parse(std::ifstream(dir / "endpoints.json"));
  EXPECT_FALSE(j.contains("modbus"));
  for (const char* name : {"x", "y", "z", "relay"}) {
    const auto& link = hardware::link_config(written.supply, name);
    EXPECT_EQ(link.kind, hardware::ModbusLinkConfig::Kind::rtu) << name;
    EXPECT_EQ(link.rtu.device, j.at("modbus_links").at(name).get<std::string>()) << name;
    if (std::string(name) != "relay") {
      EXPECT_DOUBLE_EQ(link.max_requests_per_s, 8.0) << name << ": the preset's pacing is kept";
    }
  }
}

}  // namespace
}  // namespace helmcal::sim

namespace helmcal::sim {
namespace {

// The simulation control reaches each link on its own, as an operator trying faults by hand.
TEST(SimulatedPerAxisLab, TheControlInjectsFaultsOnOneLink) {
  sim::SimulatedLab lab(hardware::load_lab_config(kRidenLab));
  lab.start();
  SimControlClient control(lab.endpoints().control);
  EXPECT_NE(control.command("links?").find("x: drop=0"), std::string::npos);
  EXPECT_NE(control.command("fault link x model=60121").find("model=60121"), std::string::npos);
  EXPECT_EQ(lab.per_axis_supply().unit(0).model_id(), 60121);
  EXPECT_EQ(lab.per_axis_supply().unit(1).model_id(), 60062) << "the other units are untouched";
  control.command("fault link y unplug late=0.5 late_ms=100");
  EXPECT_TRUE(lab.per_axis_supply().unplugged(1));
  EXPECT_DOUBLE_EQ(lab.per_axis_supply().faults(1).late_probability, 0.5);
  EXPECT_FALSE(lab.per_axis_supply().unplugged(2));
  EXPECT_THROW(control.command("fault link relay model=60062"), hardware::HardwareError) << "a relay board has no model";
  EXPECT_THROW(control.command("fault link w drop=1"), hardware::HardwareError);
  control.command("fault clear");
  EXPECT_EQ(lab.per_axis_supply().unit(0).model_id(), 60062) << "cleared back to the configured model";
  EXPECT_FALSE(lab.per_axis_supply().unplugged(1));
  EXPECT_DOUBLE_EQ(lab.per_axis_supply().faults(1).late_probability, 0.0);
}

TEST(SimulatedPerAxisLab, OneUnitHasNoLinksToFault) {
  sim::SimulatedLab lab(hardware::load_lab_config(std::string(HELMCAL_SOURCE_DIR) + "/config/simulated.yaml"));
  lab.start();
  SimControlClient control(lab.endpoints().control);
  EXPECT_EQ(control.command("links?"), "links=one");
  try {
    control.command("fault link x drop=1");
    FAIL() << "accepted";
  } catch (const hardware::HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("topology: per_axis"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace helmcal::sim

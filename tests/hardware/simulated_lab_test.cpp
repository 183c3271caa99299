// The simulated lab assembled: the real drivers, built by make_lab from lab_config(), talk to it
// over loopback TCP and pseudo-terminals, and the simulation control changes what they see.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "common/error.hpp"
#include "hardware/assembly/lab.hpp"
#include "hardware/assembly/lab_with_operator.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "hardware/sim/sim_control_client.hpp"
#include "support/eventually.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using namespace helmcal;
using namespace std::chrono_literals;
using hardware::Vec3;

const std::string kSimulated = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated.yaml";

// Mean field over n samples, sensor frame.
Vec3 mean_field(hardware::Magnetometer& m, int n) {
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < n; ++i) sum += m.read(1000ms).field_ut;
  return sum / n;
}

class SimulatedLabTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config = hardware::load_lab_config(kSimulated);
    lab = std::make_unique<sim::SimulatedLab>(config);
    lab->start();
  }
  hardware::LabConfig config;
  std::unique_ptr<sim::SimulatedLab> lab;
};

TEST_F(SimulatedLabTest, EndpointsAreLoopbackAndFilledIntoTheConfig) {
  const auto e = lab->endpoints();
  EXPECT_EQ(e.modbus.rfind("127.0.0.1:", 0), 0u) << e.modbus;
  EXPECT_EQ(e.control.rfind("tcp://127.0.0.1:", 0), 0u) << e.control;
  EXPECT_TRUE(std::filesystem::exists(e.sensor)) << e.sensor;
  EXPECT_TRUE(std::filesystem::exists(e.reference)) << e.reference;
  const auto c = lab->lab_config();
  EXPECT_EQ(c.sensors.front().bridge.serial.path, e.sensor);
  EXPECT_EQ(c.reference.serial.path, e.reference);
  EXPECT_EQ("127.0.0.1:" + std::to_string(c.supply.link.tcp.port), e.modbus);
  ASSERT_TRUE(c.simulation_control.has_value());
  EXPECT_EQ(*c.simulation_control, e.control);
}

TEST_F(SimulatedLabTest, DriversReadWhatTheWorldHolds) {
  auto drivers = sim::make_lab_with_operator(lab->lab_config());
  ASSERT_TRUE(drivers.fixture);
  drivers.supply->configure();
  EXPECT_FALSE(drivers.supply->status().outputs_on);

  EXPECT_FALSE(drivers.reference->open().empty());
  const Vec3 truth = lab->world().field_at_centre_ut();
  const Vec3 ref = mean_field(*drivers.reference, 5);
  // The reference sees the centre field plus its configured offset (0.2, -0.15, 0.1 uT).
  EXPECT_LT((ref - truth - Vec3(0.2, -0.15, 0.1)).norm(), 0.1) << ref.transpose() << " vs " << truth.transpose();

  EXPECT_FALSE(drivers.sensor().open().empty());
  const Vec3 raw = mean_field(drivers.sensor(), 8);
  // The uncalibrated sensor (Table I errors, up to ~27 uT offset on x) still sees an Earth-sized field.
  EXPECT_GT(raw.norm(), 25.0);
  EXPECT_LT(raw.norm(), 90.0);

  drivers.supply->activate();
  drivers.supply->set_currents(Vec3(0.5, 0.0, -0.25));
  const Vec3 readback = drivers.supply->read_currents();
  EXPECT_LT((readback - Vec3(0.5, 0.0, -0.25)).norm(), 0.01);
  EXPECT_TRUE(lab->supply().outputs_on());
  EXPECT_LT((lab->supply().setpoint_a() - Vec3(0.5, 0.0, -0.25)).norm(), 1e-3);
  const Vec3 coils_a(0.5, 0.0, -0.25);
  // The lab runs on real time (its serial devices stream over real pseudo-terminals): wait for
  // the coils to settle (L/R) rather than for a fixed time.
  ASSERT_TRUE(helmcal::testing::eventually([&] { return (lab->world().coil_current_a() - coils_a).norm() < 1e-4; }));
  const Vec3 expected = lab->world().config().earth_field_ut +
                        lab->world().config().coil_matrix_ut_per_a * Vec3(0.5, 0.0, -0.25);
  drivers.reference->flush();
  EXPECT_LT((mean_field(*drivers.reference, 5) - expected - Vec3(0.2, -0.15, 0.1)).norm(), 0.1);
  drivers.supply->deactivate();
  EXPECT_FALSE(lab->supply().outputs_on());
}

TEST_F(SimulatedLabTest, TurningTheFixtureChangesTheSensorReadingAsRPredicts) {
  auto drivers = sim::make_lab_with_operator(lab->lab_config());
  drivers.sensor().open();
  // Put a strong coil field on z so the turn makes a large, unambiguous change.
  lab->supply().set_outputs(true);
  lab->supply().set_setpoint_a(Vec3(0.0, 0.0, -1.0));  // Bz = 43.5 - 40.8 = 2.7 uT; Bx = 20.2
  ASSERT_TRUE(helmcal::testing::eventually(
      [&] { return (lab->world().coil_current_a() - Vec3(0.0, 0.0, -1.0)).norm() < 1e-4; }));  // slew, then L/R
  drivers.sensor().flush();
  const Vec3 before = mean_field(drivers.sensor(), 8);
  const Vec3 truth_before = lab->world().field_in_sensor_frame_ut();

  drivers.fixture->set_orientation(hardware::Orientation::z180);
  EXPECT_EQ(drivers.fixture->orientation(), hardware::Orientation::z180);
  EXPECT_EQ(lab->world().orientation(), hardware::Orientation::z180);
  const Vec3 truth_after = lab->world().field_in_sensor_frame_ut();
  EXPECT_TRUE(truth_after.isApprox(hardware::rotation(hardware::Orientation::z180) * truth_before, 1e-6));

  drivers.sensor().flush();
  const Vec3 after = mean_field(drivers.sensor(), 8);
  // R = diag(-1, -1, 1): x and y change sign in the sensor frame. The sensor's own offset (Ax =
  // -0.45 * 60 uT) does not turn with the field, so compare the changes, which it cancels.
  const Vec3 change = after - before;
  const Vec3 truth_change = truth_after - truth_before;
  // The raw output is the field divided by the scale B of Table I (Bx = 1.0193, By = 1.1066).
  EXPECT_GT(std::abs(truth_change.x()), 30.0);  // the test is only meaningful for a large change
  EXPECT_NEAR(change.x(), truth_change.x() / 1.0193, 1.5) << change.transpose() << " vs " << truth_change.transpose();
  EXPECT_NEAR(change.z(), truth_change.z(), 1.5);  // z does not turn
}

TEST_F(SimulatedLabTest, ControlReadsTheSupplyAndInjectsFaults) {
  sim::SimControlClient control(lab->endpoints().control);
  lab->supply().set_outputs(true);
  lab->supply().set_setpoint_a(Vec3(0.25, -0.5, 0.0));
  const auto s = control.supply_state();
  EXPECT_TRUE(s.outputs_on);
  EXPECT_LT((s.setpoint_a - Vec3(0.25, -0.5, 0.0)).norm(), 1e-3);

  control.trip_supply(0);
  EXPECT_EQ(lab->supply().status_bits() & 1u, 1u);
  EXPECT_FALSE(lab->supply().outputs_on());
  EXPECT_EQ(control.supply_state().status_bits & 1u, 1u);

  control.set_modbus_faults({0.5, 0.25, 20, 0.125});
  EXPECT_DOUBLE_EQ(lab->modbus_faults().drop_probability, 0.5);
  EXPECT_EQ(lab->modbus_faults().late_ms, 20);

  sim::SimSerialFaults f;
  f.garbage_probability = 0.2;
  f.overflow = true;
  control.set_serial_faults("sensor", f);
  EXPECT_DOUBLE_EQ(lab->sensor_faults().garbage_probability, 0.2);
  EXPECT_TRUE(lab->sensor_faults().overflow);
  f = {};
  f.stalled = true;
  control.set_serial_faults("reference", f);
  EXPECT_TRUE(lab->reference_faults().stalled);

  control.clear_faults();
  EXPECT_EQ(lab->modbus_faults().drop_probability, 0.0);
  EXPECT_FALSE(lab->sensor_faults().overflow);
  EXPECT_FALSE(lab->reference_faults().stalled);
}

TEST_F(SimulatedLabTest, OverflowFaultReachesTheDriver) {
  auto drivers = sim::make_lab_with_operator(lab->lab_config());
  drivers.sensor().open();
  sim::SimControlClient control(lab->endpoints().control);
  sim::SimSerialFaults f;
  f.overflow = true;
  control.set_serial_faults("sensor", f);
  drivers.sensor().flush();
  bool seen = false;
  for (int i = 0; i < 10 && !seen; ++i) seen = drivers.sensor().read(1000ms).overflow;
  EXPECT_TRUE(seen);
}

TEST_F(SimulatedLabTest, WrittenConfigAndEndpointsServeASecondClient) {
  const helmcal::test_support::TempDir scratch("simlab");
  const auto& dir = scratch.path();
  lab->write_lab_config((dir / "lab.yaml").string());
  lab->write_endpoints_json((dir / "endpoints.json").string());

  const auto written = hardware::load_lab_config((dir / "lab.yaml").string());
  EXPECT_FALSE(written.simulation.IsDefined() && !written.simulation.IsNull());
  ASSERT_TRUE(written.simulation_control.has_value());
  EXPECT_EQ(*written.simulation_control, lab->endpoints().control);
  EXPECT_EQ(written.sensors.front().bridge.serial.path, lab->endpoints().sensor);
  EXPECT_EQ(written.supply.link.tcp.port, lab->lab_config().supply.link.tcp.port);
  EXPECT_EQ(written.supply.channels[1].setpoint.ref.address, 1);  // the preset resolved from elsewhere

  std::ifstream in(dir / "endpoints.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("modbus").get<std::string>(), lab->endpoints().modbus);
  EXPECT_EQ(j.at("sensor").get<std::string>(), lab->endpoints().sensor);
  EXPECT_EQ(j.at("reference").get<std::string>(), lab->endpoints().reference);
  EXPECT_EQ(j.at("control").get<std::string>(), lab->endpoints().control);
  EXPECT_FALSE(j.contains("sensors")) << "a one-sensor lab's endpoints stay as they were";

  auto drivers = sim::make_lab_with_operator(written);
  drivers.supply->configure();
  EXPECT_FALSE(drivers.reference->open().empty());
}

TEST(SimulatedLabConfig, BadSimulationSectionIsAnInputError) {
  auto config = hardware::load_lab_config(kSimulated);
  config.simulation = YAML::Load("wrld: {}\n");
  try {
    sim::SimulatedLab lab(config);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'wrld' in simulation; allowed:"), std::string::npos) << e.what();
  }
  config.simulation = YAML::Node();
  EXPECT_THROW(sim::SimulatedLab{config}, InputError);
}

}  // namespace

namespace {

// simulation.supply_link: rtu: the supply is also served as Modbus RTU on a pseudo-terminal, the
// endpoints name it and the lab config the simulator hands out drives the supply through it.
TEST(SimulatedLabRtu, SupplyOverRtuIsInTheEndpointsAndTheLabConfig) {
  auto config = hardware::load_lab_config(kSimulated);
  config.simulation = YAML::Clone(config.simulation);
  config.simulation["supply_link"] = "rtu";
  sim::SimulatedLab lab(config);
  lab.start();
  const auto e = lab.endpoints();
  EXPECT_EQ(e.modbus_rtu.rfind("/dev/pts/", 0), 0u) << e.modbus_rtu;
  const auto c = lab.lab_config();
  EXPECT_EQ(c.supply.link.kind, hardware::ModbusLinkConfig::Kind::rtu);
  EXPECT_EQ(c.supply.link.rtu.device, e.modbus_rtu);

  const helmcal::test_support::TempDir scratch("rtu");
  const auto& dir = scratch.path();
  lab.write_endpoints_json((dir / "endpoints.json").string());
  const auto j = nlohmann::json::parse(std::ifstream(dir / "endpoints.json"));
  EXPECT_EQ(j.at("modbus_rtu"), e.modbus_rtu);
  EXPECT_EQ(j.at("modbus"), e.modbus) << "TCP is kept";
  lab.write_lab_config((dir / "lab.yaml").string());
  const auto written = hardware::load_lab_config((dir / "lab.yaml").string());
  EXPECT_EQ(written.supply.link.kind, hardware::ModbusLinkConfig::Kind::rtu);
  EXPECT_EQ(written.supply.link.rtu.device, e.modbus_rtu);

  auto drivers = sim::make_lab_with_operator(c);
  drivers.supply->activate();
  drivers.supply->set_currents({0.2, 0.0, -0.1});
  EXPECT_NEAR(lab.supply().setpoint_a()(0), 0.2, 1e-9);
  EXPECT_NE(drivers.supply->describe().find("Modbus RTU"), std::string::npos) << drivers.supply->describe();
  drivers.supply->deactivate();
  EXPECT_FALSE(lab.supply().outputs_on());
}

TEST(SimulatedLabRtu, UnknownSupplyLinkIsRefused) {
  auto config = hardware::load_lab_config(kSimulated);
  config.simulation = YAML::Clone(config.simulation);
  config.simulation["supply_link"] = "udp";
  try {
    sim::check_simulated_lab(config);
    FAIL() << "udp accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("must be one of tcp, rtu"), std::string::npos) << e.what();
  }
}

}  // namespace

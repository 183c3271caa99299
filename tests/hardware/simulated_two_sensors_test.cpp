// The simulated lab with several sensors (config/simulated-two-sensors.yaml): one device per lab
// sensor, each reached by the real drivers and each seeing the world's field at its own position
// through its own mounting and distortion; faults per sensor; the simulation refused where it
// names a sensor the lab does not have.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "calibration/coil_field.hpp"
#include "common/error.hpp"
#include "hardware/assembly/lab.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/sim/sim_control_client.hpp"
#include "hardware/sim/sim_element.hpp"
#include "hardware/sim/sim_line_sensor.hpp"
#include "hardware/sim/sim_sensor.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "support/eventually.hpp"
#include "tests/support/temp_dir.hpp"

// A named namespace: the test files are built as one unity source.
namespace two_sensors_test {

using namespace helmcal;
using namespace std::chrono_literals;
using hardware::Mat3;
using hardware::Vec3;
namespace fs = std::filesystem;

const std::string kTwoSensors = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-two-sensors.yaml";

Vec3 mean_field(hardware::Magnetometer& m, int n) {
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < n; ++i) sum += m.read(1000ms).field_ut;
  return sum / n;
}

hardware::Magnetometer& named(const hardware::Lab& lab, const std::string& name) {
  for (const auto& s : lab.sensors) {
    if (s.name == name) return *s.device;
  }
  throw std::runtime_error("no sensor " + name);
}

TEST(SimulatedTwoSensors, TheShippedConfigLoadsWithBothSensors) {
  const auto c = hardware::load_lab_config(kTwoSensors);
  ASSERT_EQ(c.sensors.size(), 2u);
  EXPECT_EQ(c.sensors[0].name, "adcs");
  EXPECT_EQ(c.sensors[0].kind, hardware::SensorKind::hmc5883l_bridge);
  EXPECT_EQ(c.sensors[1].name, "boom");
  EXPECT_EQ(c.sensors[1].kind, hardware::SensorKind::line);
  ASSERT_TRUE(c.sensors[1].position_m.has_value());
  EXPECT_DOUBLE_EQ(c.sensors[1].position_m->z(), 0.08);
  ASSERT_TRUE(c.coils.geometry.has_value());
  EXPECT_NO_THROW(sim::check_simulated_lab(c));
  // The geometry makes the boom's position matter: a departure well above the sensors' noise.
  EXPECT_GT(calibration::field_departure_ppm(*c.coils.geometry, *c.sensors[1].position_m), 100.0);
}

class TwoSensorLabTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config = hardware::load_lab_config(kTwoSensors);
    lab = std::make_unique<sim::SimulatedLab>(config);
    lab->start();
  }
  hardware::LabConfig config;
  std::unique_ptr<sim::SimulatedLab> lab;
};

TEST_F(TwoSensorLabTest, EverySensorHasItsOwnDeviceAndStableLink) {
  const auto e = lab->endpoints();
  ASSERT_EQ(e.sensors.size(), 2u);
  EXPECT_EQ(e.sensor, e.sensors.at("adcs"));
  EXPECT_NE(e.sensors.at("adcs"), e.sensors.at("boom"));
  EXPECT_EQ(fs::path(e.sensors.at("boom")).filename(), "boom");
  for (const auto& s : e.sensors) EXPECT_TRUE(fs::exists(s.second)) << s.first << " " << s.second;
  const auto c = lab->lab_config();
  EXPECT_EQ(c.find_sensor("adcs")->bridge.serial.path, e.sensors.at("adcs"));
  EXPECT_EQ(c.find_sensor("boom")->line.serial.path, e.sensors.at("boom"));
  EXPECT_EQ(lab->sensor_names(), (std::vector<std::string>{"adcs", "boom"}));

  helmcal::test_support::TempDir dir("two-sensors");
  const std::string json_path = (dir.path() / "endpoints.json").string();
  lab->write_endpoints_json(json_path);
  std::ifstream in(json_path);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("sensor"), e.sensors.at("adcs"));
  EXPECT_EQ(j.at("sensors").at("boom"), e.sensors.at("boom"));

  // The written config, read back by another process, reaches both devices.
  const std::string config_path = (dir.path() / "lab.yaml").string();
  lab->write_lab_config(config_path);
  const auto back = hardware::load_lab_config(config_path);
  EXPECT_EQ(back.find_sensor("adcs")->bridge.serial.path, e.sensors.at("adcs"));
  EXPECT_EQ(back.find_sensor("boom")->line.serial.path, e.sensors.at("boom"));
}

TEST_F(TwoSensorLabTest, EachDriverReadsTheFieldAtItsPositionThroughItsDistortion) {
  // The truths, as the simulator read them from the same file.
  const std::string& file = config.source_path;
  const sim::SimSensorConfig adcs =
      sim::parse_sim_sensor_config(config.simulation["sensors"]["adcs"], file, "simulation.sensors.adcs");
  const sim::SimLineSensorConfig boom =
      sim::parse_sim_line_sensor_config(config.simulation["sensors"]["boom"], file, "simulation.sensors.boom");

  auto drivers = hardware::make_lab(lab->lab_config());
  ASSERT_EQ(drivers.sensors.size(), 2u);
  EXPECT_FALSE(named(drivers, "adcs").open().empty());
  EXPECT_FALSE(named(drivers, "boom").open().empty());

  // A strong field along z: 2 A -> ~80 uT against Earth's 43.5, so the boom's off-centre
  // departure (~790 ppm) is some 0.05 uT.
  const Vec3 current_a(0.3, -0.2, -2.0);
  lab->supply().set_outputs(true);
  lab->supply().set_setpoint_a(current_a);
  ASSERT_TRUE(helmcal::testing::eventually([&] { return (lab->world().coil_current_a() - current_a).norm() < 1e-6; }));

  const sim::World& world = lab->world();
  const Vec3 adcs_truth = sim::sensed_field_ut(world, adcs.truth, adcs.mounting, adcs.position_m, adcs.truth_field_ut);
  const Vec3 adcs_unmounted = sim::sensed_field_ut(world, adcs.truth, Mat3::Identity(), adcs.position_m, adcs.truth_field_ut);
  ASSERT_GT((adcs_truth - adcs_unmounted).norm(), 0.5);  // the 1 deg mounting is visible
  named(drivers, "adcs").flush();
  const Vec3 adcs_read = mean_field(named(drivers, "adcs"), 24);
  EXPECT_LT((adcs_read - adcs_truth).norm(), 0.12) << adcs_read.transpose() << " vs " << adcs_truth.transpose();

  const Vec3 boom_truth = sim::sensed_field_ut(world, boom.truth, boom.mounting, boom.position_m, boom.truth_field_ut);
  const Vec3 boom_if_centred = sim::sensed_field_ut(world, boom.truth, boom.mounting, Vec3::Zero(), boom.truth_field_ut);
  ASSERT_GT((boom_truth - boom_if_centred).norm(), 0.04);  // its position is visible
  // The control tells another process the same field where each sensor is.
  sim::SimControlClient control(lab->endpoints().control);
  const Vec3 at_boom = world.field_in_sensor_frame_at_ut(boom.position_m);
  EXPECT_LT((control.field_at_sensor_ut("boom") - at_boom).norm(), 1e-6);
  EXPECT_GT((at_boom - world.field_in_sensor_frame_ut()).norm(), 0.04);
  EXPECT_LT((control.field_at_sensor_ut("adcs") - world.field_in_sensor_frame_ut()).norm(), 1e-6);
  named(drivers, "boom").flush();
  const Vec3 boom_read = mean_field(named(drivers, "boom"), 40);
  EXPECT_LT((boom_read - boom_truth).norm(), 0.02) << boom_read.transpose() << " vs " << boom_truth.transpose();
  lab->supply().set_outputs(false);
}

TEST_F(TwoSensorLabTest, OneSensorUnplugsWhileTheOtherReads) {
  auto drivers = hardware::make_lab(lab->lab_config());
  named(drivers, "adcs").open();
  named(drivers, "boom").open();
  const auto e = lab->endpoints();
  sim::SimControlClient control(e.control);
  sim::SimSerialFaults unplug;
  unplug.unplugged = true;
  control.set_sensor_faults("boom", unplug);
  EXPECT_TRUE(lab->sensor_faults("boom").unplugged);
  EXPECT_FALSE(lab->sensor_faults("adcs").unplugged);
  EXPECT_FALSE(lab->sensor_faults().unplugged);  // the primary is adcs
  EXPECT_TRUE(helmcal::testing::eventually([&] { return !fs::exists(e.sensors.at("boom")); }));
  EXPECT_TRUE(fs::exists(e.sensors.at("adcs")));
  EXPECT_GT(mean_field(named(drivers, "adcs"), 4).norm(), 25.0);
  EXPECT_THROW(named(drivers, "boom").read(300ms), hardware::HardwareError);
  const std::string faults = control.command("faults?");
  EXPECT_NE(faults.find("sensor:boom garbage=0 partial=0 stall=off unplugged=yes"), std::string::npos) << faults;
  EXPECT_NE(faults.find("sensor:adcs garbage=0 partial=0 stall=off unplugged=no"), std::string::npos) << faults;

  control.clear_faults();
  EXPECT_FALSE(lab->sensor_faults("boom").unplugged);
  EXPECT_TRUE(helmcal::testing::eventually([&] { return fs::exists(e.sensors.at("boom")); }));
  named(drivers, "boom").open();
  EXPECT_GT(mean_field(named(drivers, "boom"), 4).norm(), 25.0);
  EXPECT_THROW(control.command("fault sensor:nobody unplug"), hardware::HardwareError);
  EXPECT_THROW(control.field_at_sensor_ut("nobody"), hardware::HardwareError);
  EXPECT_THROW(lab->set_sensor_faults("nobody", {}), JobError);
}

// The config file with one replacement, parsed and checked as `helmcal validate` does.
std::string refusal_of(const std::string& from, const std::string& to) {
  std::ifstream in(kTwoSensors);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find(from);
  if (at == std::string::npos) return "the test's text is not in the file: " + from;
  text.replace(at, from.size(), to);
  try {
    const auto c = hardware::parse_lab_config(YAML::Load(text), kTwoSensors);
    sim::check_simulated_lab(c);
  } catch (const InputError& e) {
    const std::string what = e.what();
    return what.substr(what.find("simulated-two-sensors.yaml"));
  }
  return "no error";
}

TEST(SimulatedTwoSensors, ASimulationEntryMustNameALabSensorOfItsType) {
  EXPECT_EQ(refusal_of("    boom:\n      type: line\n      # A different", "    mast:\n      type: line\n      # A different")
                .rfind("simulated-two-sensors.yaml:105:5: simulation.sensors.mast names no sensor of the lab (its "
                       "sensors: adcs, boom)", 0),
            0u)
      << refusal_of("    boom:\n      type: line\n      # A different", "    mast:\n      type: line\n      # A different");
  const std::string wrong_type = refusal_of("    boom:\n      type: line\n      # A", "    boom:\n      type: hmc5883l_bridge\n      # A");
  EXPECT_EQ(wrong_type.rfind("simulated-two-sensors.yaml:106:13: simulation.sensors.boom.type is hmc5883l_bridge but the "
                             "lab's sensor 'boom' is line", 0),
            0u)
      << wrong_type;
  const std::string unreadable = refusal_of("    tag: M\n", "    tag: R\n");
  EXPECT_EQ(unreadable.rfind("simulated-two-sensors.yaml:53:5: sensors.boom cannot read the simulated line sensor", 0), 0u)
      << unreadable;
  const std::string both = refusal_of("  sensors:\n    adcs:\n      type: hmc", "  sensor: {}\n  sensors:\n    adcs:\n      type: hmc");
  EXPECT_NE(both.find("give either simulation.sensor:"), std::string::npos) << both;
}

TEST(SimulatedWorld, TheFieldAtAPointIsTheCentreFieldWithoutGeometryOrAtTheCentre) {
  sim::WorldConfig wc;
  wc.coil_time_constant_s = 0.0;
  wc.coil_matrix_ut_per_a << 40.3, 0.35, -0.2, -0.25, 39.6, 0.3, 0.15, -0.3, 40.8;
  sim::World plain(wc);
  plain.set_drive_current(Vec3(0.4, -1.1, 0.7));
  plain.set_orientation(hardware::Orientation::y180);
  EXPECT_EQ(plain.field_in_sensor_frame_at_ut(Vec3(0.05, 0.02, 0.1)), plain.field_in_sensor_frame_ut());

  wc.geometry = CoilGeometry{};
  sim::World shaped(wc);
  shaped.set_drive_current(Vec3(0.4, -1.1, 0.7));
  shaped.set_orientation(hardware::Orientation::y180);
  EXPECT_EQ(shaped.field_in_sensor_frame_at_ut(Vec3::Zero()), shaped.field_in_sensor_frame_ut());
  // Off the centre: the position turns with the fixture into the coil frame, the field there
  // turns back into the fixture frame.
  const Vec3 p(0.05, 0.02, 0.1);
  const Mat3 r = hardware::rotation(hardware::Orientation::y180);
  const Vec3 want = r.transpose() * (wc.earth_field_ut + calibration::coil_matrix_at(*wc.geometry, wc.coil_matrix_ut_per_a, r * p) *
                                                              Vec3(0.4, -1.1, 0.7));
  const Vec3 got = shaped.field_in_sensor_frame_at_ut(p);
  EXPECT_LT((got - want).norm(), 1e-12);
  EXPECT_GT((got - shaped.field_in_sensor_frame_ut()).norm(), 1e-3);
}

}  // namespace two_sensors_test

// Several sensors in one lab config: `sensors: {NAME: {...}}` beside the one-sensor `sensor:`,
// each refused at file:line for what a person gets wrong.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "hardware/lab_config.hpp"

namespace lab_sensors_test {

using namespace helmcal;

const std::string kSource = HELMCAL_SOURCE_DIR;

std::string lab_with(const std::string& sensors) {
  return "name: test lab\n"
         "supply:\n"
         "  register_map: presets/simulated-supply.yaml\n"
         "  link: {type: tcp, host: 127.0.0.1, port: 1502}\n" +
         sensors +
         "reference:\n"
         "  serial: {path: /dev/ttyUSB1, baud: 9600}\n";
}

hardware::LabConfig parse(const std::string& text) {
  return hardware::parse_lab_config(YAML::Load(text), kSource + "/config/test.yaml");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    const std::string what = e.what();
    const std::string prefix = kSource + "/config/";
    return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
  }
  return "no error";
}

const std::string kTwo =
    "sensors:\n"
    "  adcs:\n"
    "    serial: /dev/ttyUSB0\n"
    "    rate_hz: 75\n"
    "    mounting: ADCS board\n"
    "  boom:\n"
    "    type: line\n"
    "    serial: {path: /dev/ttyUSB2, baud: 115200}\n"
    "    tag: M\n"
    "    unit: uT\n"
    "    rate_hz: 40\n"
    "    position_m: [0, 0, 0.08]\n";

TEST(LabSensors, TheOneSensorFormIsOneSensorNamedSensor) {
  const auto c = parse(lab_with("sensor:\n  serial: /dev/ttyUSB0\n"));
  ASSERT_EQ(c.sensors.size(), 1u);
  EXPECT_EQ(c.primary_sensor().name, "sensor");
  EXPECT_EQ(c.primary_sensor().kind, hardware::SensorKind::hmc5883l_bridge);
  EXPECT_EQ(c.primary_sensor().serial().path, "/dev/ttyUSB0");
  EXPECT_FALSE(c.primary_sensor().position_m.has_value());
}

TEST(LabSensors, SeveralSensorsKeepTheirOrderTypesAndPlaces) {
  const auto c = parse(lab_with(kTwo));
  ASSERT_EQ(c.sensors.size(), 2u);
  EXPECT_EQ(c.sensors[0].name, "adcs");
  EXPECT_EQ(c.sensors[0].kind, hardware::SensorKind::hmc5883l_bridge);
  EXPECT_EQ(c.sensors[0].mounting, "ADCS board");
  EXPECT_EQ(c.sensors[1].name, "boom");
  EXPECT_EQ(c.sensors[1].kind, hardware::SensorKind::line);
  EXPECT_EQ(c.sensors[1].line.tag, "M");
  EXPECT_EQ(c.sensors[1].line.unit, hardware::FieldUnit::uT);
  EXPECT_DOUBLE_EQ(c.sensors[1].rate_hz(), 40.0);
  EXPECT_EQ(c.sensors[1].serial().baud, 115200);
  ASSERT_TRUE(c.sensors[1].position_m.has_value());
  EXPECT_DOUBLE_EQ(c.sensors[1].position_m->z(), 0.08);
  ASSERT_NE(c.find_sensor("boom"), nullptr);
  EXPECT_EQ(c.find_sensor("spare"), nullptr);
}

TEST(LabSensors, EachMistakeIsRefusedWhereItIs) {
  EXPECT_EQ(error_of(lab_with("sensor:\n  serial: /dev/ttyUSB0\n" + kTwo)).substr(0, 14), "test.yaml:8:3:");
  EXPECT_NE(error_of(lab_with("sensor:\n  serial: /dev/ttyUSB0\n" + kTwo)).find("not both"), std::string::npos);
  EXPECT_EQ(error_of(lab_with("sensors:\n  ADCS: {serial: /dev/ttyUSB0}\n")).rfind("test.yaml:6:3: sensor name 'ADCS' must be a C identifier", 0), 0u);
  EXPECT_EQ(error_of(lab_with("sensors:\n  a: {serial: /dev/ttyUSB0}\n  a: {serial: /dev/ttyUSB3}\n")),
            "test.yaml:7:3: sensor 'a' is named twice in sensors: give each its own name");
  EXPECT_EQ(error_of(lab_with("sensors:\n  a: {serial: /dev/ttyUSB0, typo: 1}\n")).rfind("test.yaml:6:29: unknown key 'typo' in sensors.a", 0), 0u);
  EXPECT_EQ(error_of(lab_with("sensors:\n  a: {serial: /dev/ttyUSB0, type: rm3100}\n")).rfind("test.yaml:6:35: sensors.a.type", 0), 0u);
  EXPECT_EQ(error_of(lab_with("sensors: []\n")).rfind("test.yaml:5:10: sensors must map", 0), 0u);
  EXPECT_NE(error_of(lab_with("")).find("missing section 'sensor:'"), std::string::npos);
}

TEST(LabSensors, TwoSensorsOnOnePortAreRefused) {
  const std::string e = error_of(lab_with("sensors:\n  a: {serial: /dev/ttyUSB0}\n  b: {type: line, serial: /dev/ttyUSB0}\n"));
  EXPECT_NE(e.find("sensors.b.serial.path is /dev/ttyUSB0, the port sensors.a.serial.path already names"), std::string::npos) << e;
  EXPECT_EQ(e.rfind("test.yaml:7:", 0), 0u) << e;
}

}  // namespace lab_sensors_test

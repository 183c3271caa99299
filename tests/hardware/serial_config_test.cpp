// The sensor: and reference: sections of a lab config.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "common/error.hpp"
#include "hardware/serial/magnetometer_config.hpp"

namespace {

using helmcal::InputError;
using namespace helmcal::hardware;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(SensorConfig, ParsesEveryKey) {
  const YAML::Node n = YAML::Load(R"(
serial: {path: /dev/ttyUSB0, baud: 57600, parity: E, data_bits: 7, stop_bits: 2}
gain_lsb_per_gauss: 820
rate_hz: 15
averaging: 8
axis_order: [x, y, z]
axis_signs: [1, -1, -1]
checksum: false
open_timeout_ms: 2500
command_timeout_ms: 300
max_consecutive_bad_lines: 5
reconnect_attempts: 2
reconnect_delay_ms: 50
self_test_samples: 8
)");
  const SensorConfig c = parse_sensor_config(n, "lab.yaml");
  EXPECT_EQ(c.serial.path, "/dev/ttyUSB0");
  EXPECT_EQ(c.serial.baud, 57600);
  EXPECT_EQ(c.serial.parity, 'E');
  EXPECT_EQ(c.serial.data_bits, 7);
  EXPECT_EQ(c.serial.stop_bits, 2);
  EXPECT_EQ(c.gain_lsb_per_gauss, 820);
  EXPECT_DOUBLE_EQ(c.rate_hz, 15);
  EXPECT_EQ(c.averaging, 8);
  EXPECT_EQ(c.axes.order, (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(c.axes.sign, (std::array<int, 3>{1, -1, -1}));
  EXPECT_FALSE(c.checksum);
  EXPECT_EQ(c.open_timeout.count(), 2500);
  EXPECT_EQ(c.command_timeout.count(), 300);
  EXPECT_EQ(c.max_consecutive_bad_lines, 5);
  EXPECT_EQ(c.reconnect_attempts, 2);
  EXPECT_EQ(c.reconnect_delay.count(), 50);
  EXPECT_EQ(c.self_test_samples, 8);
}

TEST(SensorConfig, DefaultsFollowTheChipRegisterOrder) {
  const SensorConfig c = parse_sensor_config(YAML::Load("serial: /dev/pts/3"), "lab.yaml");
  EXPECT_EQ(c.serial.path, "/dev/pts/3");
  EXPECT_EQ(c.gain_lsb_per_gauss, 1090);
  EXPECT_EQ(c.axes.order, (std::array<int, 3>{0, 2, 1}));  // X, Z, Y
  const SensorConfig s = parse_sensor_config(YAML::Load("serial: /dev/pts/3\naxis_order: yxz"), "lab.yaml");
  EXPECT_EQ(s.axes.order, (std::array<int, 3>{1, 0, 2}));
}

TEST(SensorConfig, BadValuesNameFileLineAndKey) {
  const auto bad = [](const char* yaml) {
    return error_of([&] { parse_sensor_config(YAML::Load(yaml), "lab.yaml"); });
  };
  EXPECT_NE(bad("serial: /dev/ttyUSB0\ngain_lsb_per_gauss: 1000").find("lab.yaml:2:21: sensor.gain_lsb_per_gauss"),
            std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB0\ngian: 1090").find("lab.yaml:2:1: unknown key 'gian' in sensor; allowed: serial,"), std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB0\naveraging: 3").find("sensor.averaging"), std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB0\nrate_hz: fast").find("got 'fast'"), std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB0\naxis_order: [x, x, y]").find("axis_order"), std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB0\naxis_signs: [1, 2, 1]").find("axis_signs"), std::string::npos);
  EXPECT_NE(bad("serial: {baud: 9600}").find("sensor.serial.path"), std::string::npos);
  EXPECT_NE(bad("serial: {path: /dev/ttyUSB0, parity: X}").find("sensor.serial.parity"), std::string::npos);
  EXPECT_NE(bad("serial: {path: /dev/ttyUSB0, backend: tcp}").find("tcp://"), std::string::npos);
  EXPECT_NE(bad("gain_lsb_per_gauss: 1090").find("sensor.serial"), std::string::npos);
  EXPECT_NE(error_of([] { parse_sensor_config(YAML::Node(), "lab.yaml"); }).find("missing section 'sensor'"),
            std::string::npos);
}

TEST(ReferenceConfig, ParsesAFluxgateLineWithoutCode) {
  const YAML::Node n = YAML::Load(R"(
serial: {path: "tcp://10.0.0.5:4001"}
format: regex
regex: 'X=(\S+) Y=(\S+) Z=(\S+) uT'
checksum: false
unit: uT
axis_order: [y, x, z]
axis_signs: [1, 1, -1]
identify_command: ""
query: "MEAS?"
query_period_ms: 50
init_commands: ["UNIT UT", "AVG 4"]
rate_hz: 10
max_field_ut: 200
)");
  const ReferenceConfig c = parse_reference_config(n, "lab.yaml");
  EXPECT_EQ(c.format, "regex");
  EXPECT_EQ(c.unit, FieldUnit::uT);
  EXPECT_EQ(c.query, "MEAS?");
  EXPECT_EQ(c.query_period.count(), 50);
  EXPECT_EQ(c.init_commands.size(), 2u);
  EXPECT_TRUE(c.identify_command.empty());
  EXPECT_DOUBLE_EQ(c.max_field_ut, 200);
}

TEST(ReferenceConfig, BadValuesNameFileLineAndKey) {
  const auto bad = [](const char* yaml) {
    return error_of([&] { parse_reference_config(YAML::Load(yaml), "ref.yaml"); });
  };
  EXPECT_NE(bad("serial: /dev/ttyUSB1\nunit: T").find("ref.yaml:2:7: reference.unit"), std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB1\nformat: regex").find("reference.regex"), std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB1\nformat: regex\nregex: '(a)(b)'").find("three capture groups"),
            std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB1\nformat: regex\nregex: '(a'").find("not a valid regular expression"),
            std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB1\nfields: [1, 2]").find("reference.fields"), std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB1\nfields: [1, 2, 4]").find("reference.fields names field 4"), std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB1\nquery_period_ms: 0").find("reference.query_period_ms"), std::string::npos);
  EXPECT_NE(bad("serial: /dev/ttyUSB1\nseperator: ';'").find("unknown key 'seperator' in reference; allowed:"), std::string::npos);
}

}  // namespace

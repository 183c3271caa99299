// The lab config: the shipped files parse, and every mistake is located and explained.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "common/error.hpp"
#include "hardware/lab_config.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using namespace helmcal;
namespace fs = std::filesystem;

const std::string kSource = HELMCAL_SOURCE_DIR;

// A minimal valid lab, so each test changes one thing. Written next to the config folder so the
// preset path resolves.
std::string minimal_lab(const std::string& extra) {
  return "name: test lab\n"
         "supply:\n"
         "  register_map: presets/simulated-supply.yaml\n"
         "  link: {type: tcp, host: 127.0.0.1, port: 1502}\n"
         "sensor:\n"
         "  serial: /dev/ttyUSB0\n"
         "reference:\n"
         "  serial: {path: /dev/ttyUSB1, baud: 9600}\n" +
         extra;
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

TEST(LabConfig, TheShippedSimulatedLabParses) {
  const auto c = hardware::load_lab_config(kSource + "/config/simulated.yaml");
  EXPECT_EQ(c.name, "simulated lab");
  EXPECT_DOUBLE_EQ(c.coils.matrix_ut_per_a(1, 1), 40.0);
  EXPECT_EQ(c.supply.link.kind, hardware::ModbusLinkConfig::Kind::tcp);
  EXPECT_DOUBLE_EQ(c.supply.limits.max_current_a, 3.0);
  EXPECT_EQ(c.sensors.front().bridge.gain_lsb_per_gauss, 1090);
  EXPECT_FALSE(c.simulation_control.has_value());
  ASSERT_TRUE(c.simulation.IsMap());
  EXPECT_TRUE(c.simulation["world"].IsMap());
  EXPECT_TRUE(c.document.IsMap());
}

TEST(LabConfig, TheRidenExampleParses) {
  const auto c = hardware::load_lab_config(kSource + "/config/example-riden-lab.yaml");
  // Three units on three by-path ports (a Riden's CH340 has no serial number, so its by-id names
  // cannot tell the units apart), the relay board on a fourth: one link each.
  const auto links = hardware::supply_links(c.supply);
  ASSERT_EQ(links.size(), 4u);
  for (const auto& l : links) {
    EXPECT_EQ(l.config.kind, hardware::ModbusLinkConfig::Kind::rtu) << l.name;
    EXPECT_EQ(l.endpoint.rfind("/dev/serial/by-path/", 0), 0u) << l.endpoint;
    EXPECT_EQ(l.unit_ids, std::vector<int>{1}) << l.name;
  }
  EXPECT_EQ(c.supply.channels[2].link, "z");
  ASSERT_TRUE(c.supply.channels[0].polarity.has_value());
  EXPECT_EQ(c.supply.channels[0].polarity->ref.link, "relay");
  ASSERT_TRUE(c.supply.channels[1].identify.has_value());
  EXPECT_TRUE(c.supply.channels[1].identify->accepts(60062));
  EXPECT_FALSE(c.supply.channels[1].identify->accepts(60121)) << "an RD6012 is not an RD6006";
  EXPECT_EQ(c.supply.channels[1].identify->serial_number_address, 1) << "Baldanos/rd6006 registers.md";
  EXPECT_EQ(c.supply.channels[1].identify->firmware_address, 3);
  EXPECT_EQ(c.sensors.front().bridge.axes.order, (std::array<int, 3>{0, 2, 1}));
  EXPECT_EQ(c.reference.format, "regex");
  EXPECT_DOUBLE_EQ(c.coils.matrix_ut_per_a(2, 2), 41.2);
  EXPECT_TRUE(c.simulation.IsNull() || !c.simulation);
}

TEST(LabConfig, MinimalLabKeepsDefaults) {
  const auto c = parse(minimal_lab(""));
  EXPECT_EQ(c.name, "test lab");
  EXPECT_TRUE(c.coils.matrix_ut_per_a.isApprox(hardware::CoilConfig{}.matrix_ut_per_a));
  EXPECT_EQ(c.reference.serial.baud, 9600);
}

TEST(LabConfig, TheHilSectionsMonitorSettleIsReadAndBoundedWhereItIs) {
  EXPECT_EQ(parse(minimal_lab("")).hil.monitor_settle_ms, 20);
  EXPECT_EQ(parse(minimal_lab("hil: {monitor_settle_ms: 45}\n")).hil.monitor_settle_ms, 45);
  const std::string e = error_of(minimal_lab("hil: {monitor_settle_ms: -1}\n"));
  EXPECT_NE(e.find("monitor_settle_ms"), std::string::npos) << e;
  EXPECT_NE(e.find("test.yaml:9"), std::string::npos) << e;
}

TEST(LabConfig, FullCoilMatrixAndSimulationControl) {
  const auto c = parse(minimal_lab("coils:\n  matrix_ut_per_a: [[40, 0.5, 0], [0, 39, 0], [0.25, 0, 41]]\n"
                                   "simulation_control: tcp://127.0.0.1:5555\n"));
  EXPECT_DOUBLE_EQ(c.coils.matrix_ut_per_a(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(c.coils.matrix_ut_per_a(2, 0), 0.25);
  ASSERT_TRUE(c.simulation_control.has_value());
  EXPECT_EQ(*c.simulation_control, "tcp://127.0.0.1:5555");
}

TEST(LabConfig, UnknownTopLevelKeyListsTheAllowedOnes) {
  EXPECT_EQ(error_of(minimal_lab("coil:\n  matrix_ut_per_a: [40, 40, 40]\n")),
            "test.yaml:9:1: unknown key 'coil' in the top level; allowed: name, description, coils, supply, identify, "
            "sensor, sensors, reference, monitor, simulation_control, simulation, hil");
}

TEST(LabConfig, ErrorsInsideSectionsAreLocated) {
  EXPECT_EQ(error_of(minimal_lab("coils:\n  matrix_ut_per_a: [40, 40, forty]\n")),
            "test.yaml:10:29: coils.matrix_ut_per_a[2] must be a finite number in uT/A (got 'forty')");
  EXPECT_EQ(error_of(minimal_lab("coils:\n  earth_field: 50\n")).rfind("test.yaml:10:3: unknown key 'earth_field' in coils", 0),
            0u);
  EXPECT_NE(error_of(minimal_lab("coils:\n  matrix_ut_per_a: [40, 0, 40]\n")).find("test.yaml:10:20: coils.matrix_ut_per_a is singular"),
            std::string::npos);
  EXPECT_EQ(error_of(minimal_lab("simulation_control: 127.0.0.1:5555\n")).rfind("test.yaml:9:21: simulation control endpoint", 0), 0u);
  EXPECT_EQ(error_of(minimal_lab("simulation: 3\n")).rfind("test.yaml:9:13: simulation must be a map", 0), 0u);
}

TEST(LabConfig, MissingSectionsSayWhatToAdd) {
  EXPECT_EQ(error_of("name: x\nsensor: {serial: /dev/ttyUSB0}\nreference: {serial: /dev/ttyUSB1}\n"),
            "test.yaml: missing section 'supply:' (the Modbus coil supply, docs/modbus.md); see docs/lab-config.md");
  EXPECT_NE(error_of(minimal_lab("").substr(0, minimal_lab("").find("reference:"))).find("missing section 'reference:'"),
            std::string::npos);
}

TEST(LabConfig, FileProblems) {
  const helmcal::test_support::TempDir scratch("labcfg");
  const auto& dir = scratch.path();
  const std::string bad = (dir / "bad.yaml").string();
  std::ofstream(bad) << "name: [unclosed\n";
  try {
    hardware::load_lab_config(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ":", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid YAML"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "empty.yaml") << "";
  EXPECT_THROW(hardware::load_lab_config((dir / "empty.yaml").string()), InputError);
  EXPECT_THROW(hardware::load_lab_config((dir / "missing.yaml").string()), InputError);
}

// A real lab's bench mistakes, refused where the config names them.
std::string riden_lab(const std::string& sensor_rate, const std::string& y_device, const std::string& extra = "") {
  return "name: bench\n"
         "supply:\n"
         "  register_map: presets/riden-rd6012.yaml\n"
         "  links:\n"
         "    x: {device: /dev/serial/by-path/socket-1}\n"
         "    y: {device: " + y_device + "}\n"
         "    z: {device: /dev/serial/by-path/socket-3}\n"
         "    relay: {device: /dev/serial/by-path/socket-4}\n"
         "  limits: {max_current_a: 3.0, max_slew_a_per_s: 2.0, readback_tolerance_a: 0.01}\n"
         "sensor:\n"
         "  serial: /dev/serial/by-path/socket-5\n"
         "  rate_hz: " + sensor_rate + "\n"
         "reference:\n"
         "  serial: {path: /dev/serial/by-path/socket-6, baud: 9600}\n" + extra;
}

TEST(LabConfig, ARealBridgeTakesOnlyTheChipsRates) {
  EXPECT_EQ(error_of(riden_lab("75", "/dev/serial/by-path/socket-2")), "no error");
  EXPECT_EQ(error_of(riden_lab("7.5", "/dev/serial/by-path/socket-2")), "no error");
  const std::string e = error_of(riden_lab("10", "/dev/serial/by-path/socket-2"));
  EXPECT_EQ(e.rfind("test.yaml:12:12: sensor.rate_hz 10 Hz is not a rate the HMC5883L bridge accepts", 0), 0u) << e;
  // The simulated lab's bridge takes others (up to 1000 Hz): the shipped sim-fast config runs at 500.
  EXPECT_NO_THROW(hardware::load_lab_config(kSource + "/tests/integration/sim-fast.yaml"));
}

TEST(LabConfig, OnePortNamedByTwoInstrumentsIsRefusedAtTheSecond) {
  const std::string e = error_of(riden_lab("75", "/dev/serial/by-path/socket-5"));
  EXPECT_EQ(e.rfind("test.yaml:11:11: sensor.serial.path is /dev/serial/by-path/socket-5, the port "
                    "supply.links.y.device already names",
                    0),
            0u)
      << e;
  // Two names of one port (a by-id and a by-path link to the same device) are one port.
  const helmcal::test_support::TempDir scratch("two-names");
  const auto& dir = scratch.path();
  std::ofstream(dir / "ttyUSB7").put('x');
  fs::create_symlink(dir / "ttyUSB7", dir / "by-path-name");
  fs::create_symlink(dir / "ttyUSB7", dir / "by-id-name");
  std::string text = riden_lab("75", (dir / "by-path-name").string());
  text.replace(text.find("path: /dev/serial/by-path/socket-6"), std::string("path: /dev/serial/by-path/socket-6").size(),
               "path: " + (dir / "by-id-name").string());
  const std::string two = error_of(text);
  EXPECT_NE(two.find("reference.serial.path is " + (dir / "by-id-name").string()), std::string::npos) << two;
  EXPECT_NE(two.find("both lead to " + (dir / "ttyUSB7").string()), std::string::npos) << two;
}

TEST(LabConfig, AToleranceFinerThanTheRegistersCountIsRefused) {
  std::string text = riden_lab("75", "/dev/serial/by-path/socket-2");
  text.replace(text.find("readback_tolerance_a: 0.01"), std::string("readback_tolerance_a: 0.01").size(),
               "readback_tolerance_a: 0.001");
  const std::string e = error_of(text);
  EXPECT_EQ(e.rfind("test.yaml:9:", 0), 0u) << e;
  EXPECT_NE(e.find("supply.limits.readback_tolerance_a 0.001 A is finer than supply.channels.x can resolve: its "
                   "setpoint counts in 0.01 A and its readback in 0.01 A"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("set at least 0.01 A"), std::string::npos) << e;
}

TEST(LabConfig, TheIdentifySectionNamesEachAxissUnitBySerialNumber) {
  const auto c = parse(riden_lab("75", "/dev/serial/by-path/socket-2",
                                 "identify:\n  x: {serial_number: \"00012345\"}\n  z: {serial_number: 12347}\n"));
  EXPECT_EQ(c.supply.channels[0].identify->expect_serial, "00012345");
  EXPECT_EQ(c.supply.channels[1].identify->expect_serial, "") << "y not named: not checked";
  EXPECT_EQ(c.supply.channels[2].identify->expect_serial, "00012347") << "written as the Riden tools show it";
  const std::string twice = error_of(riden_lab("75", "/dev/serial/by-path/socket-2",
                                               "identify:\n  x: {serial_number: \"1\"}\n  y: {serial_number: \"01\"}\n"));
  EXPECT_NE(twice.find("identify.y.serial_number is identify.x.serial_number too"), std::string::npos) << twice;
  const std::string letters =
      error_of(riden_lab("75", "/dev/serial/by-path/socket-2", "identify:\n  x: {serial_number: A12}\n"));
  EXPECT_NE(letters.find("identify.x.serial_number must be the unit's serial number in decimal digits"),
            std::string::npos)
      << letters;
  // The simulated supply's map documents no serial number: nothing to check it against.
  const std::string undocumented = error_of(minimal_lab("identify:\n  x: {serial_number: \"1\"}\n"));
  EXPECT_NE(undocumented.find("identify.x.serial_number cannot be checked"), std::string::npos) << undocumented;
}

}  // namespace

namespace {

TEST(LabConfigCoilGeometry, PerAxisAndScalarFormsParse) {
  const auto c = parse(minimal_lab("coils:\n  geometry: {shape: square, size_m: [1.0, 0.95, 0.9], spacing_m: [0.545, 0.52, 0.49]}\n"));
  ASSERT_TRUE(c.coils.geometry.has_value());
  EXPECT_EQ(c.coils.geometry->axes[1].shape, CoilShape::square);
  EXPECT_DOUBLE_EQ(c.coils.geometry->axes[1].size_m, 0.95);
  EXPECT_DOUBLE_EQ(c.coils.geometry->axes[2].spacing_m, 0.49);
  const auto r = parse(minimal_lab("coils:\n  geometry: {shape: [round, square, round], size_m: 1.2, spacing_m: 0.6}\n"));
  ASSERT_TRUE(r.coils.geometry.has_value());
  EXPECT_EQ(r.coils.geometry->axes[0].shape, CoilShape::round);
  EXPECT_EQ(r.coils.geometry->axes[1].shape, CoilShape::square);
  for (const auto& a : r.coils.geometry->axes) {
    EXPECT_DOUBLE_EQ(a.size_m, 1.2);
    EXPECT_DOUBLE_EQ(a.spacing_m, 0.6);
  }
  EXPECT_FALSE(parse(minimal_lab("")).coils.geometry.has_value());
}

// The start of an error, so a mismatch prints both.
std::string head_of(const std::string& error, const std::string& prefix) { return error.substr(0, prefix.size()); }

TEST(LabConfigCoilGeometry, BadValuesAreRefusedWhereTheyAre) {
  const std::pair<std::string, std::string> cases[] = {
      {"{shape: oval, size_m: 1, spacing_m: 0.5}", "test.yaml:10:21: coils.geometry.shape must be square or round (got 'oval')"},
      {"{shape: [square, oval, round], size_m: 1, spacing_m: 0.5}", "test.yaml:10:30: coils.geometry.shape[1] must be square or round"},
      {"{shape: square, size_m: [1, 0, 1], spacing_m: 0.5}", "test.yaml:10:37: coils.geometry.size_m must be the y pair's side"},
      {"{shape: square, size_m: 1, spacing_m: -0.5}", "test.yaml:10:51: coils.geometry.spacing_m must be the distance between the x pair's coils"},
      {"{shape: square, size_m: 1, spacing_m: 4}", "test.yaml:10:51: coils.geometry.spacing_m must be the distance"},
      {"{shape: square, size_m: 1}", "test.yaml:10:13: coils.geometry is missing spacing_m"},
      {"{shape: square, size_m: 1, spacing_m: 0.5, turns: 20}", "test.yaml:10:56: unknown key 'turns' in coils.geometry"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(head_of(error_of(minimal_lab("coils:\n  geometry: " + c.first + "\n")), c.second), c.second) << c.first;
  }
}

std::string two_sensor_lab(const std::string& boom_position) {
  return "name: test lab\n"
         "coils:\n"
         "  geometry: {shape: square, size_m: 1.0, spacing_m: 0.545}\n"
         "supply:\n"
         "  register_map: presets/simulated-supply.yaml\n"
         "  link: {type: tcp, host: 127.0.0.1, port: 1502}\n"
         "sensors:\n"
         "  adcs: {serial: /dev/ttyUSB0}\n"
         "  boom: {type: line, serial: /dev/ttyUSB2, position_m: " + boom_position + "}\n"
         "reference:\n"
         "  serial: {path: /dev/ttyUSB1, baud: 9600}\n";
}

TEST(LabConfigCoilGeometry, ASensorOutsideTheCoilsIsRefusedAtItsPosition) {
  EXPECT_EQ(parse(two_sensor_lab("[0, 0, 0.08]")).sensors.size(), 2u);
  // 0.3 m is beyond half the 0.545 m spacing: in some orientation the sensor is outside a pair.
  const std::string want = "test.yaml:9:56: the sensor 'boom' is 0.300 m from the coil centre";
  EXPECT_EQ(head_of(error_of(two_sensor_lab("[0, 0.3, 0]")), want), want);
}

}  // namespace

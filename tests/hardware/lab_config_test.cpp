// The lab config: the shipped files parse, and every mistake is located and explained.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "hardware/lab_config.hpp"

namespace {

using namespace helmcal;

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
  EXPECT_EQ(c.sensor.gain_lsb_per_gauss, 1090);
  EXPECT_FALSE(c.simulation_control.has_value());
  ASSERT_TRUE(c.simulation.IsMap());
  EXPECT_TRUE(c.simulation["world"].IsMap());
  EXPECT_TRUE(c.document.IsMap());
}

TEST(LabConfig, TheRidenExampleParses) {
  const auto c = hardware::load_lab_config(kSource + "/config/example-riden-lab.yaml");
  // Three units on three by-id ports, the relay board on a fourth: one link each.
  const auto links = hardware::supply_links(c.supply);
  ASSERT_EQ(links.size(), 4u);
  for (const auto& l : links) {
    EXPECT_EQ(l.config.kind, hardware::ModbusLinkConfig::Kind::rtu) << l.name;
    EXPECT_EQ(l.endpoint.rfind("/dev/serial/by-id/", 0), 0u) << l.endpoint;
    EXPECT_EQ(l.unit_ids, std::vector<int>{1}) << l.name;
  }
  EXPECT_EQ(c.supply.channels[2].link, "z");
  ASSERT_TRUE(c.supply.channels[0].polarity.has_value());
  EXPECT_EQ(c.supply.channels[0].polarity->ref.link, "relay");
  ASSERT_TRUE(c.supply.channels[1].identify.has_value());
  EXPECT_TRUE(c.supply.channels[1].identify->accepts(60062));
  EXPECT_FALSE(c.supply.channels[1].identify->accepts(60121)) << "an RD6012 is not an RD6006";
  EXPECT_EQ(c.sensor.axes.order, (std::array<int, 3>{0, 2, 1}));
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
            "test.yaml:9:1: unknown key 'coil' in the top level; allowed: name, description, coils, supply, "
            "sensor, reference, simulation_control, simulation");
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
  const auto dir = std::filesystem::temp_directory_path() / ("helmcal-labcfg-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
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
  std::filesystem::remove_all(dir);
}

}  // namespace

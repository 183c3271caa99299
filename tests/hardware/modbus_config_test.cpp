// The `supply:` section: presets, inline overrides, and refusals that name file:line:column.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "common/error.hpp"
#include "hardware/modbus/modbus_coil_supply.hpp"
#include "hardware/modbus/supply_config.hpp"
#include "modbus_sim_fixture.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::hardware {
namespace {

std::string error_of(const std::string& yaml, const std::string& file = "lab.yaml") {
  try {
    parse_supply_config(YAML::Load(yaml), file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ModbusConfig, SimulatedPresetGivesTheIssueMap) {
  const auto c = testing::sim_supply_config(1502);
  for (int i = 0; i < 3; ++i) {
    const auto& ch = c.channels[i];
    EXPECT_EQ(ch.unit_id, 1);
    EXPECT_EQ(ch.setpoint.ref.table, RegisterTable::holding);
    EXPECT_EQ(ch.setpoint.ref.address, i);
    EXPECT_EQ(ch.setpoint.type, ValueType::int16);
    EXPECT_DOUBLE_EQ(ch.setpoint.scale_a_per_count, 1e-4);
    EXPECT_EQ(ch.readback.ref.table, RegisterTable::input);
    EXPECT_EQ(ch.readback.ref.address, i);
    EXPECT_EQ(ch.output_enable.ref.address, 3);
    ASSERT_TRUE(ch.status);
    EXPECT_EQ(ch.status->ref.address, 6);
    ASSERT_EQ(ch.status->faults.size(), 4u);
    EXPECT_EQ(ch.status->faults[3].name, "watchdog expired");
    EXPECT_FALSE(ch.polarity);
  }
  ASSERT_TRUE(c.watchdog);
  EXPECT_EQ(c.watchdog->ref.address, 4);
  EXPECT_EQ(c.link.tcp.port, 1502);
  EXPECT_EQ(c.link.response_timeout, std::chrono::milliseconds(100));
  EXPECT_NE(c.source.find("simulated-supply.yaml"), std::string::npos);
}

TEST(ModbusConfig, InlineKeysOverrideThePresetAtAnyDepth) {
  const auto c = testing::sim_supply_config(
      1502, "channels: {y: {setpoint: {address: 40, type: int32, word_order: low_first}}}\nwatchdog: null");
  EXPECT_EQ(c.channels[1].setpoint.ref.address, 40);
  EXPECT_EQ(c.channels[1].setpoint.type, ValueType::int32);
  EXPECT_EQ(c.channels[1].setpoint.word_order, WordOrder::low_first);
  EXPECT_DOUBLE_EQ(c.channels[1].setpoint.scale_a_per_count, 1e-4) << "kept from the preset";
  EXPECT_EQ(c.channels[0].setpoint.ref.address, 0);
  EXPECT_FALSE(c.watchdog);
}

TEST(ModbusConfig, RidenPresetHasOneLinkPerUnitAndPolarityRelays) {
  const auto c = parse_supply_config(
      YAML::Load("register_map: " + testing::preset_path("riden-rd6006.yaml") +
                 "\nlimits: {max_current_a: 5.0, max_slew_a_per_s: 2.0, readback_tolerance_a: 0.02}"),
      "lab.yaml");
  for (int i = 0; i < 3; ++i) {
    const auto& ch = c.channels[i];
    EXPECT_EQ(ch.link, kAxisNames[i]);
    const auto& link = link_config(c, ch.link);
    EXPECT_EQ(link.kind, ModbusLinkConfig::Kind::rtu);
    EXPECT_EQ(link.rtu.baud, 115200);
    EXPECT_EQ(link.rtu.device, "/dev/ttyUSB" + std::to_string(i));
    EXPECT_DOUBLE_EQ(link.max_requests_per_s, 8.0);
    EXPECT_EQ(ch.unit_id, 1);
    EXPECT_EQ(ch.setpoint.ref.address, 9);
    EXPECT_EQ(ch.setpoint.type, ValueType::uint16);
    EXPECT_DOUBLE_EQ(ch.setpoint.scale_a_per_count, 1e-3);
    EXPECT_EQ(ch.readback.ref.address, 11);
    EXPECT_EQ(ch.output_enable.ref.address, 18);
    ASSERT_TRUE(ch.polarity);
    EXPECT_EQ(ch.polarity->ref.link, "relay");
    EXPECT_EQ(ch.polarity->ref.table, RegisterTable::coil);
    EXPECT_EQ(ch.polarity->ref.address, i);
    ASSERT_TRUE(ch.status);
    EXPECT_EQ(ch.status->ref.address, 16);
    ASSERT_TRUE(ch.identify);
    EXPECT_EQ(ch.identify->ref.address, 0);
    EXPECT_EQ(ch.identify->expected_text(), "60060-60064");
  }
  EXPECT_FALSE(c.watchdog);
}

// Each model of the family: its model ids and its current scale (docs/modbus.md, the presets'
// sources). A unit answering another model's id is accepted by exactly one preset.
TEST(ModbusConfig, RidenFamilyPresetsEachAcceptTheirOwnModelIds) {
  struct Model {
    const char* preset;
    long id;
    double scale_a_per_count;
  };
  const Model models[] = {{"riden-rd6006.yaml", 60062, 1e-3},  {"riden-rd6006p.yaml", 60065, 1e-4},
                          {"riden-rd6012.yaml", 60121, 1e-2},  {"riden-rd6018.yaml", 60181, 1e-2},
                          {"riden-rd6024.yaml", 60241, 1e-2},  {"riden-tcp-gateway.yaml", 60062, 1e-3}};
  for (const auto& m : models) {
    const auto c = parse_supply_config(
        YAML::Load("register_map: " + testing::preset_path(m.preset) +
                   "\nlimits: {max_current_a: 5.0, max_slew_a_per_s: 2.0, readback_tolerance_a: 0.02}"),
        "lab.yaml");
    EXPECT_DOUBLE_EQ(c.channels[0].setpoint.scale_a_per_count, m.scale_a_per_count) << m.preset;
    EXPECT_DOUBLE_EQ(c.channels[0].readback.scale_a_per_count, m.scale_a_per_count) << m.preset;
    ASSERT_TRUE(c.channels[0].identify) << m.preset;
    EXPECT_TRUE(c.channels[0].identify->accepts(m.id)) << m.preset;
    EXPECT_EQ(supply_links(c).size(), 4u) << m.preset;
  }
  const auto fits = presets_accepting(testing::preset_path(""), RegisterTable::holding, 0, 60121);
  ASSERT_EQ(fits.size(), 1u);
  EXPECT_EQ(fits[0].rfind("riden-rd6012.yaml", 0), 0u) << fits[0];
  EXPECT_EQ(presets_accepting(testing::preset_path(""), RegisterTable::holding, 0, 60065).size(), 1u);
  EXPECT_TRUE(presets_accepting(testing::preset_path(""), RegisterTable::holding, 0, 12345).empty());
}

// RTU unit ids: 0 is the broadcast (never answers), libmodbus refuses > 247. Over TCP a gateway
// routes on the whole byte.
TEST(ModbusConfig, RtuUnitIdsAreOneTo247) {
  const std::string rtu = "register_map: " + testing::preset_path("simulated-supply.yaml") +
                          "\nlink: {type: rtu, device: /dev/ttyUSB0}\n";
  for (const char* bad : {"0", "248", "255"}) {
    const auto e = error_of(rtu + "channel_defaults: {unit_id: " + bad + "}");
    EXPECT_NE(e.find("unit_id must be 1..247 on the RTU link 'default' (got " + std::string(bad) + ")"), std::string::npos) << e;
    EXPECT_NE(e.find("broadcast"), std::string::npos) << e;
  }
  EXPECT_NO_THROW(parse_supply_config(YAML::Load(rtu + "channel_defaults: {unit_id: 247}"), "lab.yaml"));
  EXPECT_NO_THROW(testing::sim_supply_config(1502, "channel_defaults: {unit_id: 255}")) << "TCP: 0..255";
  // A register of its own on another link is checked against that link's kind.
  const auto e = error_of("register_map: " + testing::preset_path("simulated-supply.yaml") +
                          "\nlinks: {relay: {type: rtu, device: /dev/ttyUSB3}}\n"
                          "channels: {x: {polarity: {link: relay, unit_id: 0, table: coil, address: 0}}}");
  EXPECT_NE(e.find("supply.channels.x.polarity.unit_id must be 1..247 on the RTU link 'relay'"), std::string::npos) << e;
}

TEST(ModbusConfig, NamedLinksAreValidated) {
  const std::string sim = "register_map: " + testing::preset_path("simulated-supply.yaml") + "\n";
  auto e = error_of(sim + "channels: {y: {link: why}}");
  EXPECT_NE(e.find("supply.channels.y.link names 'why', which is not defined (links: default)"), std::string::npos) << e;
  EXPECT_NE(e.find("lab.yaml:"), std::string::npos) << "names the file and line: " << e;
  e = error_of(sim + "links: {a: {type: tcp, port: 1502}}\nchannels: {z: {status: {link: b}}}");
  EXPECT_NE(e.find("supply.channels.z.status.link names 'b', which is not defined (links: default, a)"), std::string::npos) << e;
  e = error_of(sim + "links: {a: {type: rtu, device: /dev/ttyUSB0}, b: {type: rtu, device: /dev/ttyUSB0}}\n"
                     "channels: {x: {link: a}, y: {link: b}}");
  EXPECT_NE(e.find("links 'a' and 'b' are both on /dev/ttyUSB0"), std::string::npos) << e;
  e = error_of(sim + "links: {default: {type: tcp}}");
  EXPECT_NE(e.find("the default link is supply.link"), std::string::npos) << e;
  e = error_of(sim + "links: {a: {type: tcp, max_requests_per_s: -1}}\nchannels: {x: {link: a}}");
  EXPECT_NE(e.find("supply.links.a.max_requests_per_s must be >= 0"), std::string::npos) << e;
  // A link nobody uses is not checked, so supply.link may be left out when every channel names one.
  const auto c = parse_supply_config(
      YAML::Load(sim + "link: {type: rtu}\nlinks: {a: {type: tcp, port: 1502}}\nwatchdog: null\n"
                       "channel_defaults: {link: a}"),
      "lab.yaml");
  const auto links = supply_links(c);
  ASSERT_EQ(links.size(), 1u);
  EXPECT_EQ(links[0].name, "a");
  EXPECT_EQ(links[0].endpoint, "127.0.0.1:1502");
}

TEST(ModbusConfig, IdentifyTakesValuesAndRanges) {
  const std::string sim = "register_map: " + testing::preset_path("simulated-supply.yaml") + "\n";
  const auto c = parse_supply_config(
      YAML::Load(sim + "channel_defaults: {identify: {table: input, address: 9, name: model, expect: [7, {min: 10, max: 12}]}}"),
      "lab.yaml");
  ASSERT_TRUE(c.channels[2].identify);
  const auto& id = *c.channels[2].identify;
  EXPECT_TRUE(id.accepts(7));
  EXPECT_TRUE(id.accepts(11));
  EXPECT_FALSE(id.accepts(8));
  EXPECT_EQ(id.expected_text(), "7, 10-12");
  EXPECT_NE(error_of(sim + "channel_defaults: {identify: {address: 0, expect: []}}").find("must be a list"), std::string::npos);
  EXPECT_NE(error_of(sim + "channel_defaults: {identify: {address: 0}}").find("identify.expect is missing"), std::string::npos);
  EXPECT_NE(error_of(sim + "channel_defaults: {identify: {address: 0, expect: [{min: 5, max: 2}]}}").find("min <= max"),
            std::string::npos);
}

TEST(ModbusConfig, TheGuardianWatchesASupplyWithoutADeviceWatchdog) {
  EXPECT_FALSE(needs_guardian(testing::sim_supply_config(1502))) << "the preset's watchdog is 1000 ms";
  EXPECT_TRUE(needs_guardian(testing::sim_supply_config(1502, "watchdog: null")));
  EXPECT_TRUE(needs_guardian(testing::sim_supply_config(
      1502, "watchdog: {table: holding, address: 4, timeout_ms: 0}")));
  EXPECT_TRUE(needs_guardian(testing::sim_supply_config(1502, "guardian: always")));
  EXPECT_FALSE(needs_guardian(testing::sim_supply_config(1502, "watchdog: null\nguardian: never")));
  try {
    testing::sim_supply_config(1502, "guardian: sometimes");
    FAIL() << "guardian: sometimes was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("guardian"), std::string::npos) << e.what();
  }
}

TEST(ModbusConfig, UnknownKeyNamesFileLineAndColumn) {
  const auto e = error_of("link: {type: tcp, host: 127.0.0.1, port: 502}\nlimitz: {}\n");
  EXPECT_NE(e.find("lab.yaml:2:1"), std::string::npos) << e;
  EXPECT_NE(e.find("limitz"), std::string::npos) << e;
}

TEST(ModbusConfig, WrongTypeNamesTheKey) {
  const auto e = error_of("limits:\n  max_current_a: two\n");
  EXPECT_NE(e.find("lab.yaml:2:18"), std::string::npos) << e;
  EXPECT_NE(e.find("supply.limits.max_current_a"), std::string::npos) << e;
  EXPECT_NE(error_of("channels: {x: {setpoint: {type: int64}}}").find("int16, uint16"), std::string::npos);
  EXPECT_NE(error_of("channels: {x: {setpoint: {word_order: middle}}}").find("high_first"), std::string::npos);
  EXPECT_NE(error_of("link: {type: udp}").find("must be one of tcp, rtu (got 'udp')"), std::string::npos);
}

TEST(ModbusConfig, MissingRegisterIsRefused) {
  const auto e = error_of("channels: {x: {setpoint: {address: 0}}}");
  EXPECT_NE(e.find("supply.channels.x.readback has no address"), std::string::npos) << e;
  // A map built in code with a register missing: the driver refuses to exist.
  auto c = testing::sim_supply_config(1502);
  c.channels[2].output_enable.ref.address = -1;
  try {
    ModbusCoilSupply supply(c);
    FAIL() << "constructed with no z output enable";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("supply.channels.z.output_enable has no address"), std::string::npos)
        << err.what();
  }
}

TEST(ModbusConfig, LimitTheRegisterCannotHoldIsRefused) {
  const auto e = error_of("register_map: " + testing::preset_path("simulated-supply.yaml") +
                          "\nlimits: {max_current_a: 5.0}");
  EXPECT_NE(e.find("cannot hold supply.limits.max_current_a"), std::string::npos) << e;
}

TEST(ModbusConfig, WriteOnlyTableForReadbackIsRefused) {
  const auto e = error_of("register_map: " + testing::preset_path("simulated-supply.yaml") +
                          "\nchannels: {x: {setpoint: {table: input}}}");
  EXPECT_NE(e.find("supply.channels.x.setpoint.table must be holding"), std::string::npos) << e;
}

TEST(ModbusConfig, PresetIsFoundRelativeToTheConfigFile) {
  const helmcal::test_support::TempDir scratch("preset");
  const auto& dir = scratch.path();
  std::filesystem::create_directories(dir / "presets");
  std::filesystem::copy_file(testing::preset_path("simulated-supply.yaml"), dir / "presets" / "sim.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  const auto file = (dir / "lab.yaml").string();
  const auto c = parse_supply_config(YAML::Load("register_map: presets/sim.yaml"), file);
  EXPECT_EQ(c.channels[2].setpoint.ref.address, 2);
  const auto e = error_of("register_map: presets/none.yaml", file);
  EXPECT_NE(e.find("not found"), std::string::npos) << e;
  EXPECT_NE(e.find((dir / "presets" / "none.yaml").string()), std::string::npos) << e;
  // An error inside the preset names the preset file.
  std::ofstream(dir / "presets" / "bad.yaml") << "channels:\n  x: {setpoint: {adress: 1}}\n";
  const auto e2 = error_of("register_map: presets/bad.yaml", file);
  EXPECT_NE(e2.find("bad.yaml:2:"), std::string::npos) << e2;
}

}  // namespace
}  // namespace helmcal::hardware

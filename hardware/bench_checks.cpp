#include "hardware/bench_checks.hpp"

#include <cmath>
#include <filesystem>
#include <vector>

#include <fmt/format.h>

#include "common/yaml_reader.hpp"

namespace helmcal::hardware {

namespace {

// One serial port as an instrument names it: the key that names it, where that key sits.
struct NamedPort {
  std::string key;     // "supply.links.x.device", "sensor.serial.path"
  std::string path;    // as written
  YAML::Node node;     // for the message's location
  std::string identity;
};

// By-id and by-path names are symlinks to /dev/ttyUSBn: two names of one port compare equal
// where the links exist; elsewhere (validating on another machine) the names are compared.
std::string port_identity(const std::string& path) {
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(path, ec);
  return ec ? std::filesystem::path(path).lexically_normal().string() : canonical.string();
}

YAML::Node at_path(const YAML::Node& root, std::initializer_list<const char*> keys) {
  YAML::Node at;
  at.reset(root);
  for (const char* key : keys) {
    if (!at.IsMap()) return YAML::Node();
    const YAML::Node next = yaml::Section("", at, "").get(key);
    if (!next) return YAML::Node();
    at.reset(next);
  }
  return at;
}

// The innermost of `keys` that the document has, so the message points as close as it can.
YAML::Node closest(const YAML::Node& root, std::vector<const char*> keys) {
  while (!keys.empty()) {
    YAML::Node at;
    at.reset(root);
    bool found = true;
    for (const char* key : keys) {
      if (!at.IsMap() || !yaml::Section("", at, "").has(key)) {
        found = false;
        break;
      }
      at.reset(yaml::Section("", at, "").get(key));
    }
    if (found) return at;
    keys.pop_back();
  }
  return root;
}

// Ports only: a tcp:// line or the simulator's placeholder is no device two sections can fight over.
bool is_device(const std::string& path) { return !path.empty() && path.rfind("tcp://", 0) != 0 && path != "simulated"; }

std::vector<NamedPort> named_ports(const LabConfig& config, const YAML::Node& root) {
  std::vector<NamedPort> out;
  for (const SupplyLink& link : supply_links(config.supply)) {
    if (link.config.kind != ModbusLinkConfig::Kind::rtu) continue;
    const bool is_default = link.name == kDefaultLink;
    const std::string key = is_default ? "supply.link.device" : "supply.links." + link.name + ".device";
    const YAML::Node node = is_default ? closest(root, {"supply", "link", "device"})
                                       : closest(root, {"supply", "links", link.name.c_str(), "device"});
    out.push_back({key, link.config.rtu.device, node, ""});
  }
  // `section`: the keys down to the instrument's section ({"reference"}, {"sensors", "boom"}).
  const auto serial = [&](std::vector<const char*> section, const std::string& key, const SerialSettings& s) {
    std::vector<const char*> serial_keys = section;
    serial_keys.push_back("serial");
    const YAML::Node serial_node = section.size() == 1 ? at_path(root, {section[0], "serial"})
                                                       : at_path(root, {section[0], section[1], "serial"});
    std::vector<const char*> path_keys = serial_keys;
    path_keys.push_back("path");
    const YAML::Node node = serial_node && serial_node.IsScalar() ? serial_node : closest(root, path_keys);
    out.push_back({key + ".serial.path", s.path, node, ""});
  };
  for (const LabSensor& sensor : config.sensors) {
    if (config.sensors.size() == 1 && sensor.name == kSingleSensorName) {
      serial({"sensor"}, "sensor", sensor.serial());
    } else {
      serial({"sensors", sensor.name.c_str()}, "sensors." + sensor.name, sensor.serial());
    }
  }
  serial({"reference"}, "reference", config.reference.serial);
  // `use: reference` has no port of its own: the reference is the monitor.
  if (config.monitor && !config.monitor->is_reference) serial({"monitor"}, "monitor", config.monitor->line.serial);
  for (auto& p : out) p.identity = port_identity(p.path);
  return out;
}

void check_sensor_rate(const LabConfig& config, const LabSensor& sensor, const YAML::Node& root,
                       const std::string& file) {
  if (sensor.kind != SensorKind::hmc5883l_bridge) return;
  for (const double rate : kBridgeRatesHz) {
    if (std::abs(sensor.bridge.rate_hz - rate) < 1e-9) return;
  }
  const bool one = config.sensors.size() == 1 && sensor.name == kSingleSensorName;
  const std::string key = one ? "sensor" : "sensors." + sensor.name;
  throw yaml::error(file, one ? closest(root, {"sensor", "rate_hz"}) : closest(root, {"sensors", sensor.name.c_str(), "rate_hz"}),
                    fmt::format("{}.rate_hz {} Hz is not a rate the HMC5883L bridge accepts: its RATE command "
                                "takes the chip's output rates 0.75 1.5 3 7.5 15 30 75 Hz (HMC5883L datasheet, "
                                "Table 5) and refuses others; pick one of them (75 for a campaign). Only a simulated "
                                "lab (a simulation: section) takes other rates",
                                key, sensor.bridge.rate_hz));
}

void check_ports(const LabConfig& config, const YAML::Node& root, const std::string& file) {
  const std::vector<NamedPort> ports = named_ports(config, root);
  for (std::size_t i = 0; i < ports.size(); ++i) {
    if (!is_device(ports[i].path)) continue;
    for (std::size_t j = 0; j < i; ++j) {
      if (!is_device(ports[j].path) || ports[j].identity != ports[i].identity) continue;
      // Two links of the supply on one port are the supply section's own refusal (supply_config.cpp).
      if (ports[i].key.rfind("supply.", 0) == 0 && ports[j].key.rfind("supply.", 0) == 0) continue;
      const std::string same = ports[i].path == ports[j].path
                                   ? ports[i].path
                                   : fmt::format("{} (as {}: both lead to {})", ports[i].path, ports[j].path,
                                                 ports[i].identity);
      throw yaml::error(file, ports[i].node,
                        fmt::format("{} is {}, the port {} already names: one serial port carries one instrument. "
                                    "Run `helmcal ports` to see which adapter is which (by-path names follow the "
                                    "USB socket) and give each its own",
                                    ports[i].key, same, ports[j].key));
    }
  }
}

}  // namespace

bool is_simulated_lab(const LabConfig& config) {
  return (config.simulation && config.simulation.IsMap()) || config.simulation_control.has_value();
}

void check_bench(const LabConfig& config, const YAML::Node& root, const std::string& file) {
  if (!is_simulated_lab(config)) {
    for (const LabSensor& sensor : config.sensors) check_sensor_rate(config, sensor, root, file);
  }
  check_ports(config, root, file);
}

}  // namespace helmcal::hardware

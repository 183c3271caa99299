#include "hardware/lab_sensors.hpp"

#include <cctype>
#include <set>

namespace helmcal::hardware {

namespace {

// The keys of a sensor entry the sensor parsers do not read.
const std::vector<std::string_view> kEntryKeys{"type", "position_m", "mounting"};

bool is_c_identifier(const std::string& name) {
  if (name.empty() || name.size() > 32) return false;
  if (!(std::islower(static_cast<unsigned char>(name[0])))) return false;
  for (const char c : name) {
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_')) {
      return false;
    }
  }
  return true;
}

LabSensor parse_entry(const YAML::Node& node, const std::string& file, const std::string& name,
                      const std::string& section) {
  const yaml::Section f(file, node, section);
  LabSensor s;
  s.name = name;
  if (auto type = f.choice("type", {"hmc5883l_bridge", "line"})) {
    s.kind = *type == "line" ? SensorKind::line : SensorKind::hmc5883l_bridge;
  }
  if (s.kind == SensorKind::line) {
    s.line = parse_reference_config(node, file, section, kEntryKeys);
  } else {
    s.bridge = parse_sensor_config(node, file, section, kEntryKeys);
  }
  if (auto p = f.triple("position_m")) s.position_m = Vec3((*p)[0], (*p)[1], (*p)[2]);
  f.read("mounting", s.mounting);
  return s;
}

}  // namespace

const char* to_string(SensorKind kind) { return kind == SensorKind::line ? "line" : "hmc5883l_bridge"; }

std::vector<LabSensor> parse_lab_sensors(const yaml::Section& top, const std::string& file) {
  const bool one = top.has("sensor");
  const bool many = top.has("sensors");
  if (one && many) {
    throw yaml::error(file, top.get("sensors"),
                      "give either sensor: (one sensor) or sensors: {NAME: {...}} (several), not both");
  }
  if (!one && !many) {
    throw InputError(file + ": missing section 'sensor:' (the HMC5883L bridge) or 'sensors:' (several "
                     "magnetometers by name); see docs/lab-config.md");
  }
  if (one) {
    const YAML::Node node = top.get("sensor");
    if (!node || node.IsNull()) throw InputError(file + ": the section 'sensor:' is empty; see docs/serial.md");
    return {parse_entry(node, file, kSingleSensorName, "sensor")};
  }
  const YAML::Node map = top.get("sensors");
  if (!map.IsMap() || map.size() == 0) {
    throw yaml::error(file, map, "sensors must map each sensor's name to its section, e.g. sensors: {adcs: {...}}");
  }
  std::vector<LabSensor> out;
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) throw yaml::error(file, kv.first, "sensor names must be plain names");
    const std::string name = kv.first.Scalar();
    if (!is_c_identifier(name)) {
      throw yaml::error(file, kv.first,
                        "sensor name '" + name + "' must be a C identifier in lower case (a-z, 0-9, _; up to 32, "
                        "starting with a letter): it names the sensor's folder and prefixes its calibration.h");
    }
    if (!seen.insert(name).second) {
      throw yaml::error(file, kv.first, "sensor '" + name + "' is named twice in sensors: give each its own name");
    }
    if (!kv.second || kv.second.IsNull()) {
      throw yaml::error(file, kv.first, "sensors." + name + " is empty: give its serial: and type: (docs/lab-config.md)");
    }
    out.push_back(parse_entry(kv.second, file, name, "sensors." + name));
  }
  return out;
}

}  // namespace helmcal::hardware

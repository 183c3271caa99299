#include "hardware/sim/sim_sensor_slots.hpp"

#include <array>
#include <map>

namespace helmcal::sim {

namespace {

// The lab config's section of one sensor, to point a refusal at it.
YAML::Node lab_sensor_node(const hardware::LabConfig& config, const std::string& name) {
  if (!config.document || !config.document.IsMap()) return YAML::Node();
  const YAML::Node many = config.document["sensors"];
  if (many && many.IsMap() && many[name]) return many[name];
  return config.document["sensor"];
}

// The simulated line sensor has one line format (docs/protocols.md): the lab's `type: line`
// sensor must read it, or every sample would be a bad line.
void check_reads_line_sensor(const hardware::LabConfig& config, const SimSensorSlot& slot) {
  const hardware::LabSensor& lab = *config.find_sensor(slot.name);
  const hardware::ReferenceConfig& r = lab.line;
  const bool reads = r.format == "fields" && r.separator == "," && r.tag == "M" &&
                     r.fields == std::array<int, 3>{1, 2, 3} && (r.field_count == 4 || r.field_count == 0) &&
                     r.unit == hardware::FieldUnit::nT && r.checksum == slot.line.checksum;
  if (reads) return;
  const std::string where = config.sensors.size() == 1 && slot.section == "simulation.sensor" ? "sensor" : "sensors." + slot.name;
  throw yaml::error(config.source_path, lab_sensor_node(config, slot.name),
                    where + " cannot read the simulated line sensor, an RM3100 streaming 'M,x,y,z" +
                        (slot.line.checksum ? "*HH" : "") + "' in nT (docs/protocols.md): give it tag: M, unit: nT, "
                        "fields: [1, 2, 3], field_count: 4, checksum: " + (slot.line.checksum ? "true" : "false") +
                        " and the default separator and format");
}

}  // namespace

std::string sensor_names_text(const hardware::LabConfig& config) {
  std::string out;
  for (const auto& s : config.sensors) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

std::vector<SimSensorSlot> parse_sensor_slots(const hardware::LabConfig& config, const yaml::Section& f) {
  const std::string& file = config.source_path;
  if (f.has("sensor") && f.has("sensors")) {
    throw f.error_at(f.get("sensors"), "give either simulation.sensor: (a lab with one sensor) or simulation.sensors: "
                                       "{NAME: {...}} (by the lab's sensor names), not both");
  }
  std::map<std::string, YAML::Node> entries;
  bool one_form = false;
  if (f.has("sensor") && !f.get("sensor").IsNull()) {
    if (config.sensors.size() != 1) {
      throw f.error_at(f.get("sensor"), "simulation.sensor: is for a lab with one sensor; this lab has " +
                                            std::to_string(config.sensors.size()) + " (" + sensor_names_text(config) +
                                            "): give simulation.sensors: {NAME: {...}} instead");
    }
    entries[config.sensors.front().name] = f.get("sensor");
    one_form = true;
  }
  if (f.has("sensors")) {
    const YAML::Node map = f.get("sensors");
    if (!map.IsMap()) {
      throw f.error_at(map, "simulation.sensors must map the lab's sensor names to their simulation, e.g. "
                            "sensors: {adcs: {type: hmc5883l_bridge}}");
    }
    for (const auto& kv : map) {
      const std::string name = kv.first.Scalar();
      if (!config.find_sensor(name)) {
        throw yaml::error(file, kv.first, "simulation.sensors." + name + " names no sensor of the lab (its sensors: " +
                                              sensor_names_text(config) + "): use one of those names");
      }
      entries[name] = kv.second;
    }
  }
  std::vector<SimSensorSlot> out;
  for (std::size_t i = 0; i < config.sensors.size(); ++i) {
    const hardware::LabSensor& lab = config.sensors[i];
    SimSensorSlot slot;
    slot.name = lab.name;
    slot.kind = lab.kind;
    slot.section = one_form ? "simulation.sensor" : "simulation.sensors." + lab.name;
    const auto found = entries.find(lab.name);
    const YAML::Node node = found == entries.end() ? YAML::Node() : found->second;
    const yaml::Section entry(file, node, slot.section);
    if (auto type = entry.choice("type", {"hmc5883l_bridge", "line"}); type && *type != hardware::to_string(lab.kind)) {
      entry.fail("type", "is " + *type + " but the lab's sensor '" + lab.name + "' is " + hardware::to_string(lab.kind) +
                             ": a simulated sensor is of its lab sensor's type");
    }
    if (lab.kind == hardware::SensorKind::line) {
      slot.line = parse_sim_line_sensor_config(node, file, slot.section);
    } else {
      slot.bridge = parse_sim_sensor_config(node, file, slot.section);
    }
    // Where the lab says the sensor is, unless the simulation puts its truth elsewhere.
    if (!entry.has("position_m") && lab.position_m) {
      slot.bridge.position_m = *lab.position_m;
      slot.line.position_m = *lab.position_m;
    }
    // Sensors left at the default seed would share their noise: give each its own.
    if (!entry.has("seed") && i > 0) {
      slot.bridge.seed += 10 * i;
      slot.line.seed += 10 * i;
    }
    if (lab.kind == hardware::SensorKind::line) check_reads_line_sensor(config, slot);
    out.push_back(std::move(slot));
  }
  return out;
}

}  // namespace helmcal::sim

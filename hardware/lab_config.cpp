#include "hardware/lab_config.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <fmt/format.h>

#include "common/yaml_reader.hpp"
#include "hardware/bench_checks.hpp"
#include "hardware/coil_geometry_config.hpp"
#include "hardware/tcp_endpoint.hpp"

namespace helmcal::hardware {

namespace {

CoilConfig parse_coils(const YAML::Node& node, const std::string& file) {
  CoilConfig coils;
  const yaml::Section f(file, node, "coils", {"matrix_ut_per_a", "earth_field_max_ut", "geometry"});
  f.read_mat3("matrix_ut_per_a", coils.matrix_ut_per_a);
  if (auto v = f.positive("earth_field_max_ut")) coils.earth_field_max_ut = *v;
  coils.geometry = parse_coil_geometry(f, "geometry");
  // Every field command goes through K^-1: a singular or tiny K would ask for absurd currents.
  const double det = coils.matrix_ut_per_a.determinant();
  if (!(std::abs(det) > 1e-6)) {
    f.fail("matrix_ut_per_a", fmt::format("is singular (determinant {}): give the coil constants in uT/A, e.g. "
                                          "[40, 40, 40]",
                                          det));
  }
  return coils;
}

// A sensor's position turns with the fixture, so it must stay between every pair's coils in every
// orientation: the Biot-Savart field beyond a coil plane is no calibration field.
void check_sensors_inside_coils(const CoilGeometry& g, const std::vector<LabSensor>& sensors, const yaml::Section& top,
                                const std::string& file) {
  double room_m = 1e9;
  for (const CoilAxisGeometry& a : g.axes) room_m = std::min({room_m, 0.5 * a.spacing_m, 0.5 * a.size_m});
  for (const LabSensor& s : sensors) {
    if (!s.position_m || s.position_m->norm() < room_m) continue;
    const YAML::Node at = top.has("sensors") ? top.get("sensors")[s.name]["position_m"] : top.get("sensor")["position_m"];
    throw yaml::error(file, at,
                      fmt::format("the sensor '{}' is {:.3f} m from the coil centre, but the coils (coils.geometry) "
                                  "leave {:.3f} m in every orientation (half the closest spacing or size): move it "
                                  "closer or check the position's unit (m)",
                                  s.name, s.position_m->norm(), room_m));
  }
}

// `identify: {x: {serial_number: "00012345"}, ...}`: the unit each supply channel must find on
// its link, by the serial number `helmcal identify` read there. A lab whose units came up on each
// other's ports is then refused before anything is written (modbus_coil_supply.cpp).
void parse_identify_section(const YAML::Node& node, const std::string& file, SupplyConfig& supply) {
  const yaml::Section f(file, node, "identify", {"x", "y", "z"});
  std::map<std::string, std::string> axis_of_serial;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!f.has(kAxisNames[i])) continue;
    const yaml::Section axis = f.child(kAxisNames[i], {"serial_number"});
    if (!axis.has("serial_number")) {
      axis.fail("serial_number", "is missing: give the serial number `helmcal identify` shows for this axis's unit");
    }
    const std::string text = yaml::as_text(file, axis.get("serial_number"), axis.name("serial_number"));
    const bool digits = !text.empty() && text.size() <= 10 &&
                        std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits || std::stoull(text) > 0xFFFFFFFFull) {
      axis.fail("serial_number", "must be the unit's serial number in decimal digits, as `helmcal identify` shows it "
                                 "(e.g. \"00012345\")");
    }
    auto& id = supply.channels[i].identify;
    if (!id || id->serial_number_address < 0) {
      axis.fail("serial_number", fmt::format("cannot be checked: the register map of channel {} ({}) documents no serial "
                                             "number register (identify.serial_number in the preset)",
                                             kAxisNames[i], supply.source));
    }
    const std::string serial = fmt::format("{:08d}", std::stoull(text));
    if (const auto [it, fresh] = axis_of_serial.emplace(serial, kAxisNames[i]); !fresh) {
      axis.fail("serial_number", "is identify." + it->second + ".serial_number too: each axis has its own unit");
    }
    id->expect_serial = serial;
  }
}

YAML::Node required(const yaml::Section& root, const char* key, const std::string& file, const char* what) {
  const YAML::Node n = root.get(key);
  if (!n || n.IsNull()) {
    throw InputError(file + ": missing section '" + key + ":' (" + what + "); see docs/lab-config.md");
  }
  return n;
}

}  // namespace

LabConfig parse_lab_config(const YAML::Node& root, const std::string& source_path, const std::string& origin_path) {
  const std::string& file = source_path;
  const yaml::Section top(file, root, "",
                          {"name", "description", "coils", "supply", "identify", "sensor", "sensors", "reference",
                           "monitor", "simulation_control", "simulation", "hil"});
  LabConfig config;
  config.source_path = source_path;
  config.document = root;
  top.read("name", config.name);
  if (config.name.empty()) config.name = source_path;
  if (top.has("coils")) config.coils = parse_coils(top.get("coils"), file);
  config.supply =
      parse_supply_config(required(top, "supply", file, "the Modbus coil supply, docs/modbus.md"), file, origin_path);
  if (const auto n = top.get("identify"); n && !n.IsNull()) parse_identify_section(n, file, config.supply);
  config.sensors = parse_lab_sensors(top, file);
  if (config.coils.geometry) check_sensors_inside_coils(*config.coils.geometry, config.sensors, top, file);
  config.reference =
      parse_reference_config(required(top, "reference", file, "the reference magnetometer, docs/serial.md"), file);
  if (top.has("hil")) {
    const yaml::Section hil = top.child("hil", {"client_timeout_ms", "monitor_settle_ms"});
    if (const auto ms = hil.integer("client_timeout_ms", 1, 60000)) config.hil.client_timeout_ms = static_cast<int>(*ms);
    if (const auto ms = hil.integer("monitor_settle_ms", 0, 10000)) config.hil.monitor_settle_ms = static_cast<int>(*ms);
  }
  config.monitor = parse_lab_monitor(top, file);
  if (const auto n = top.get("simulation_control"); n && !n.IsNull()) {
    const std::string endpoint = yaml::as_text(file, n, "simulation_control");
    try {
      parse_tcp_endpoint(endpoint);
    } catch (const InputError& e) {
      throw yaml::error(file, n, e.what());
    }
    config.simulation_control = endpoint;
  }
  if (const auto n = top.get("simulation"); n && !n.IsNull()) {
    (void)yaml::Section(file, n, "simulation");  // a map; its keys are read when the lab starts
    config.simulation = n;
  }
  check_bench(config, root, file);
  return config;
}

const LabSensor* LabConfig::find_sensor(const std::string& sensor_name) const {
  for (const LabSensor& s : sensors) {
    if (s.name == sensor_name) return &s;
  }
  return nullptr;
}

LabConfig load_lab_config(const std::string& path, const std::string& origin_path) {
  const YAML::Node root =
      yaml::parse_file(path, "the lab config", "check the path (examples are in config/)");
  if (!root || root.IsNull()) throw InputError(path + ": the lab config is empty; see docs/lab-config.md");
  try {
    return parse_lab_config(root, path, origin_path);
  } catch (const YAML::Exception& e) {
    // A backstop: every field reader reports its own location, but no yaml-cpp error may reach the
    // operator as a job failure.
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": " + e.msg + "; see docs/lab-config.md");
  }
}

}  // namespace helmcal::hardware

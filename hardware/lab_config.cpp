#include "hardware/lab_config.hpp"

#include <Eigen/LU>
#include <cmath>

#include "common/yaml_error.hpp"
#include "hardware/config_yaml.hpp"
#include "hardware/tcp_endpoint.hpp"

namespace helmcal::hardware {

namespace cy = config_yaml;

namespace {

CoilConfig parse_coils(const YAML::Node& node, const std::string& file) {
  CoilConfig coils;
  cy::check_keys(node, {"matrix_ut_per_a", "earth_field_max_ut"}, file, "coils");
  cy::read(node, "matrix_ut_per_a", coils.matrix_ut_per_a, file, "coils");
  cy::read(node, "earth_field_max_ut", coils.earth_field_max_ut, file, "coils");
  // Every field command goes through K^-1: a singular or tiny K would ask for absurd currents.
  const double det = coils.matrix_ut_per_a.determinant();
  if (!(std::abs(det) > 1e-6)) {
    throw yaml_error(file, node["matrix_ut_per_a"] ? node["matrix_ut_per_a"] : node,
                     "coils.matrix_ut_per_a is singular (determinant " + std::to_string(det) +
                         "): give the coil constants in uT/A, e.g. [40, 40, 40]");
  }
  if (coils.earth_field_max_ut <= 0.0) {
    throw yaml_error(file, node["earth_field_max_ut"], "coils.earth_field_max_ut must be positive (uT)");
  }
  return coils;
}

YAML::Node required(const YAML::Node& root, const char* key, const std::string& file, const char* what) {
  const YAML::Node n = root[key];
  if (!n || n.IsNull()) {
    throw InputError(file + ": missing section '" + key + ":' (" + what + "); see docs/lab-config.md");
  }
  return n;
}

}  // namespace

LabConfig parse_lab_config(const YAML::Node& root, const std::string& source_path) {
  const std::string& file = source_path;
  cy::check_keys(root,
                 {"name", "description", "coils", "supply", "sensor", "reference", "simulation_control", "simulation"},
                 file, "");
  LabConfig config;
  config.source_path = source_path;
  config.document = root;
  cy::read(root, "name", config.name, file, "");
  if (config.name.empty()) config.name = source_path;
  if (const auto n = root["coils"]) config.coils = parse_coils(n, file);
  config.supply = parse_supply_config(required(root, "supply", file, "the Modbus coil supply, docs/modbus.md"), file);
  config.sensor = parse_sensor_config(required(root, "sensor", file, "the HMC5883L bridge, docs/serial.md"), file);
  config.reference =
      parse_reference_config(required(root, "reference", file, "the reference magnetometer, docs/serial.md"), file);
  if (const auto n = root["simulation_control"]; n && !n.IsNull()) {
    const std::string endpoint = cy::as_string(n, file, "simulation_control");
    try {
      parse_tcp_endpoint(endpoint);
    } catch (const InputError& e) {
      throw yaml_error(file, n, e.what());
    }
    config.simulation_control = endpoint;
  }
  if (const auto n = root["simulation"]; n && !n.IsNull()) {
    cy::require_map(n, file, "simulation");
    config.simulation = n;
  }
  return config;
}

LabConfig load_lab_config(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot read the lab config; check the path (examples are in config/)");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": not valid YAML: " + e.msg);
  }
  if (!root || root.IsNull()) throw InputError(path + ": the lab config is empty; see docs/lab-config.md");
  try {
    return parse_lab_config(root, path);
  } catch (const YAML::Exception& e) {
    // A backstop: every field reader reports its own location, but no yaml-cpp error may reach the
    // operator as a job failure.
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": " + e.msg + "; see docs/lab-config.md");
  }
}

}  // namespace helmcal::hardware

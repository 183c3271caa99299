#include "hardware/lab_config.hpp"

#include <Eigen/LU>
#include <cmath>
#include <fmt/format.h>

#include "common/yaml_reader.hpp"
#include "hardware/tcp_endpoint.hpp"

namespace helmcal::hardware {

namespace {

CoilConfig parse_coils(const YAML::Node& node, const std::string& file) {
  CoilConfig coils;
  const yaml::Section f(file, node, "coils", {"matrix_ut_per_a", "earth_field_max_ut"});
  f.read_mat3("matrix_ut_per_a", coils.matrix_ut_per_a);
  if (auto v = f.positive("earth_field_max_ut")) coils.earth_field_max_ut = *v;
  // Every field command goes through K^-1: a singular or tiny K would ask for absurd currents.
  const double det = coils.matrix_ut_per_a.determinant();
  if (!(std::abs(det) > 1e-6)) {
    f.fail("matrix_ut_per_a", fmt::format("is singular (determinant {}): give the coil constants in uT/A, e.g. "
                                          "[40, 40, 40]",
                                          det));
  }
  return coils;
}

YAML::Node required(const yaml::Section& root, const char* key, const std::string& file, const char* what) {
  const YAML::Node n = root.get(key);
  if (!n || n.IsNull()) {
    throw InputError(file + ": missing section '" + key + ":' (" + what + "); see docs/lab-config.md");
  }
  return n;
}

}  // namespace

LabConfig parse_lab_config(const YAML::Node& root, const std::string& source_path) {
  const std::string& file = source_path;
  const yaml::Section top(file, root, "",
                          {"name", "description", "coils", "supply", "sensor", "reference", "simulation_control",
                           "simulation"});
  LabConfig config;
  config.source_path = source_path;
  config.document = root;
  top.read("name", config.name);
  if (config.name.empty()) config.name = source_path;
  if (top.has("coils")) config.coils = parse_coils(top.get("coils"), file);
  config.supply = parse_supply_config(required(top, "supply", file, "the Modbus coil supply, docs/modbus.md"), file);
  config.sensor = parse_sensor_config(required(top, "sensor", file, "the HMC5883L bridge, docs/serial.md"), file);
  config.reference =
      parse_reference_config(required(top, "reference", file, "the reference magnetometer, docs/serial.md"), file);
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
  return config;
}

LabConfig load_lab_config(const std::string& path) {
  const YAML::Node root =
      yaml::parse_file(path, "the lab config", "check the path (examples are in config/)");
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

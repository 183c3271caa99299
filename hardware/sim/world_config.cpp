#include "hardware/sim/world_config.hpp"

#include <Eigen/LU>
#include <cmath>

#include "common/yaml_error.hpp"
#include "hardware/config_yaml.hpp"

namespace helmcal::sim {

namespace cy = hardware::config_yaml;

WorldConfig parse_world_config(const YAML::Node& node, const std::string& file) {
  WorldConfig config;
  if (!node || node.IsNull()) return config;
  const std::string section = "simulation.world";
  cy::check_keys(node, {"coil_matrix_ut_per_a", "earth_field_ut", "coil_time_constant_s", "orientation"},
                 file, section);
  cy::read(node, "coil_matrix_ut_per_a", config.coil_matrix_ut_per_a, file, section);
  cy::read(node, "earth_field_ut", config.earth_field_ut, file, section);
  cy::read(node, "coil_time_constant_s", config.coil_time_constant_s, file, section);
  if (config.coil_time_constant_s < 0.0 || config.coil_time_constant_s > 10.0) {
    throw yaml_error(file, node["coil_time_constant_s"],
                     section + ".coil_time_constant_s must be between 0 and 10 s (L/R of the coils)");
  }
  if (std::abs(config.coil_matrix_ut_per_a.determinant()) < 1e-9) {
    throw yaml_error(file, node["coil_matrix_ut_per_a"],
                     section + ".coil_matrix_ut_per_a is singular: the coils could not make every field");
  }
  if (const auto o = node["orientation"]) {
    const auto text = cy::as_string(o, file, section + ".orientation");
    const auto parsed = hardware::parse_orientation(text);
    if (!parsed) {
      throw yaml_error(file, o, section + ".orientation must be initial, z180, y180 or x180 (got '" + text + "')");
    }
    config.orientation = *parsed;
  }
  return config;
}

}  // namespace helmcal::sim

#include "hardware/sim/world_config.hpp"

#include <Eigen/LU>
#include <cmath>

#include "common/yaml_reader.hpp"
#include "hardware/coil_geometry_config.hpp"

namespace helmcal::sim {

WorldConfig parse_world_config(const YAML::Node& node, const std::string& file) {
  WorldConfig config;
  const yaml::Section f(file, node, "simulation.world",
                        {"coil_matrix_ut_per_a", "earth_field_ut", "coil_time_constant_s", "orientation", "geometry"});
  f.read_mat3("coil_matrix_ut_per_a", config.coil_matrix_ut_per_a);
  f.read_vec3("earth_field_ut", config.earth_field_ut);
  if (auto tau_s = f.number_in("coil_time_constant_s", 0.0, 10.0)) config.coil_time_constant_s = *tau_s;
  if (std::abs(config.coil_matrix_ut_per_a.determinant()) < 1e-9) {
    f.fail("coil_matrix_ut_per_a", "is singular: the coils could not make every field");
  }
  if (auto o = f.choice("orientation", {"initial", "z180", "y180", "x180"})) {
    config.orientation = *hardware::parse_orientation(*o);
  }
  config.geometry = hardware::parse_coil_geometry(f, "geometry");
  return config;
}

}  // namespace helmcal::sim

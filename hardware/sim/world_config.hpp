#pragma once
// The `simulation.world:` section of a lab config: the true coils, ambient field and fixture of
// the simulated lab (docs/simulation.md). Deliberately apart from the lab's nominal `coils:` so a
// dry run exercises the coil-matrix estimate against a truth that differs from the nominal one.
#include <yaml-cpp/yaml.h>

#include <string>

#include "hardware/sim/world.hpp"

namespace helmcal::sim {

// Keys: coil_matrix_ut_per_a (3 rows or a diagonal), earth_field_ut [x, y, z],
// coil_time_constant_s, orientation (initial|z180|y180|x180), geometry (as coils.geometry: the true
// shapes of the pairs; SimulatedLab takes coils.geometry when it is absent). Missing keys keep the defaults of
// WorldConfig; a null node gives the defaults. Throws InputError naming file:line:column.
WorldConfig parse_world_config(const YAML::Node& node, const std::string& file);

}  // namespace helmcal::sim

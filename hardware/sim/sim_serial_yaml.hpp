#pragma once
// YAML pieces the simulated serial instruments share: vectors, axis orders and the faults block.
#include <array>
#include <string>

#include "hardware/serial/yaml_fields.hpp"
#include "hardware/sim/serial_faults.hpp"
#include "hardware/units.hpp"

namespace helmcal::sim {

hardware::Vec3 read_vec3(const hardware::YamlFields& f, const char* key, const hardware::Vec3& fallback);
SerialFaults parse_serial_faults(const YAML::Node& node, const std::string& file, const std::string& section);

}  // namespace helmcal::sim

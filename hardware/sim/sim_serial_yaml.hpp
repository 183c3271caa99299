#pragma once
// The faults block the simulated serial instruments share.
#include <yaml-cpp/yaml.h>

#include <string>

#include "common/yaml_reader.hpp"
#include "hardware/sim/serial_faults.hpp"

namespace helmcal::sim {

SerialFaults parse_serial_faults(const YAML::Node& node, const std::string& file, const std::string& section);

}  // namespace helmcal::sim

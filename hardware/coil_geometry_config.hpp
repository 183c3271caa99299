#pragma once
// `geometry:` of a coil system (the lab's `coils.geometry`, the simulated world's truth):
// `{shape: square|round or [x, y, z], size_m: S or [x, y, z], spacing_m: D or [x, y, z]}`, a
// scalar meaning the same for all three pairs (docs/lab-config.md).
#include <optional>
#include <string_view>

#include "common/coil_geometry.hpp"
#include "common/yaml_reader.hpp"

namespace helmcal::hardware {

// nullopt when `key` is absent. Refuses at file:line a missing or unknown key, a size that is not
// positive, a spacing that is negative or wider than three sizes (no cage is built so).
std::optional<CoilGeometry> parse_coil_geometry(const yaml::Section& parent, std::string_view key);

}  // namespace helmcal::hardware

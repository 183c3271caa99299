#pragma once
// Messages about YAML input that point at file:line:column, as an editor expects.
#include <yaml-cpp/yaml.h>

#include <string>

#include "common/error.hpp"

namespace helmcal {

// "lab.yaml:12:5: supply.limits.max_current_a must be a number (got 'two')"
inline std::string yaml_location(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

inline InputError yaml_error(const std::string& file, const YAML::Node& node, const std::string& what) {
  return InputError(yaml_location(file, node) + ": " + what);
}

}  // namespace helmcal

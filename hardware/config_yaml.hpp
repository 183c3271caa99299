#pragma once
// Typed reads of YAML config values with messages that point at file:line:column and say what
// to write instead. Shared by the lab config and the simulated lab's `simulation:` sections.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "hardware/units.hpp"

namespace helmcal::hardware::config_yaml {

// Throws InputError unless `node` is a map whose keys are all in `allowed` ("unknown key 'x' in
// <section>; allowed: a, b, c").
void check_keys(const YAML::Node& node, std::initializer_list<std::string_view> allowed,
                const std::string& file, const std::string& section);
void require_map(const YAML::Node& node, const std::string& file, const std::string& section);

double as_double(const YAML::Node& node, const std::string& file, const std::string& key);
int as_int(const YAML::Node& node, const std::string& file, const std::string& key);
bool as_bool(const YAML::Node& node, const std::string& file, const std::string& key);
std::string as_string(const YAML::Node& node, const std::string& file, const std::string& key);
// [x, y, z]
Vec3 as_vec3(const YAML::Node& node, const std::string& file, const std::string& key);
// Either [[r0], [r1], [r2]] (rows) or [kx, ky, kz] (a diagonal matrix).
Mat3 as_mat3(const YAML::Node& node, const std::string& file, const std::string& key);

// Reads `parent[key]` into `out` when present; leaves `out` unchanged otherwise.
// `prefix` is the dotted path of `parent`, for messages ("simulation.world").
void read(const YAML::Node& parent, const char* key, double& out, const std::string& file, const std::string& prefix);
void read(const YAML::Node& parent, const char* key, int& out, const std::string& file, const std::string& prefix);
void read(const YAML::Node& parent, const char* key, bool& out, const std::string& file, const std::string& prefix);
void read(const YAML::Node& parent, const char* key, std::string& out, const std::string& file, const std::string& prefix);
void read(const YAML::Node& parent, const char* key, Vec3& out, const std::string& file, const std::string& prefix);
void read(const YAML::Node& parent, const char* key, Mat3& out, const std::string& file, const std::string& prefix);

}  // namespace helmcal::hardware::config_yaml

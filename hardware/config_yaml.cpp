#include "hardware/config_yaml.hpp"

#include <cmath>

#include "common/yaml_error.hpp"

namespace helmcal::hardware::config_yaml {

namespace {

std::string join(std::initializer_list<std::string_view> names) {
  std::string out;
  for (auto n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

std::string scalar_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

std::string dotted(const std::string& prefix, const char* key) {
  return prefix.empty() ? std::string(key) : prefix + "." + key;
}

}  // namespace

void require_map(const YAML::Node& node, const std::string& file, const std::string& section) {
  if (!node.IsMap()) {
    throw yaml_error(file, node, (section.empty() ? std::string("the file") : section) +
                                     " must be a map of key: value (got " + scalar_text(node) + ")");
  }
}

void check_keys(const YAML::Node& node, std::initializer_list<std::string_view> allowed,
                const std::string& file, const std::string& section) {
  require_map(node, file, section);
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) {
      throw yaml_error(file, entry.first, "keys must be plain names (in " +
                                              (section.empty() ? std::string("the top level") : section) + ")");
    }
    const std::string key = entry.first.Scalar();
    bool known = false;
    for (auto a : allowed) known = known || key == a;
    if (!known) {
      throw yaml_error(file, entry.first,
                       "unknown key '" + key + "' in " + (section.empty() ? "the top level" : section) +
                           "; allowed: " + join(allowed));
    }
  }
}

double as_double(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (node.IsScalar()) {
    try {
      const double v = node.as<double>();
      if (std::isfinite(v)) return v;
    } catch (const YAML::Exception&) {
    }
  }
  throw yaml_error(file, node, key + " must be a finite number (got '" + scalar_text(node) + "')");
}

int as_int(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (node.IsScalar()) {
    try {
      return node.as<int>();
    } catch (const YAML::Exception&) {
    }
  }
  throw yaml_error(file, node, key + " must be an integer (got '" + scalar_text(node) + "')");
}

bool as_bool(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (node.IsScalar()) {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
    }
  }
  throw yaml_error(file, node, key + " must be true or false (got '" + scalar_text(node) + "')");
}

std::string as_string(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (node.IsScalar()) return node.Scalar();
  throw yaml_error(file, node, key + " must be a string (got " + scalar_text(node) + ")");
}

Vec3 as_vec3(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node.IsSequence() || node.size() != 3) {
    throw yaml_error(file, node, key + " must be a list of three numbers [x, y, z]");
  }
  Vec3 v;
  for (int i = 0; i < 3; ++i) v(i) = as_double(node[i], file, key + "[" + std::to_string(i) + "]");
  return v;
}

Mat3 as_mat3(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (node.IsSequence() && node.size() == 3 && node[0].IsScalar()) {
    return as_vec3(node, file, key).asDiagonal();
  }
  if (!node.IsSequence() || node.size() != 3) {
    throw yaml_error(file, node,
                     key + " must be three rows [[kxx, kxy, kxz], [kyx, kyy, kyz], [kzx, kzy, kzz]] "
                           "or a diagonal [kx, ky, kz]");
  }
  Mat3 m;
  for (int r = 0; r < 3; ++r) m.row(r) = as_vec3(node[r], file, key + "[" + std::to_string(r) + "]").transpose();
  return m;
}

void read(const YAML::Node& parent, const char* key, double& out, const std::string& file, const std::string& prefix) {
  if (const auto n = parent[key]) out = as_double(n, file, dotted(prefix, key));
}
void read(const YAML::Node& parent, const char* key, int& out, const std::string& file, const std::string& prefix) {
  if (const auto n = parent[key]) out = as_int(n, file, dotted(prefix, key));
}
void read(const YAML::Node& parent, const char* key, bool& out, const std::string& file, const std::string& prefix) {
  if (const auto n = parent[key]) out = as_bool(n, file, dotted(prefix, key));
}
void read(const YAML::Node& parent, const char* key, std::string& out, const std::string& file, const std::string& prefix) {
  if (const auto n = parent[key]) out = as_string(n, file, dotted(prefix, key));
}
void read(const YAML::Node& parent, const char* key, Vec3& out, const std::string& file, const std::string& prefix) {
  if (const auto n = parent[key]) out = as_vec3(n, file, dotted(prefix, key));
}
void read(const YAML::Node& parent, const char* key, Mat3& out, const std::string& file, const std::string& prefix) {
  if (const auto n = parent[key]) out = as_mat3(n, file, dotted(prefix, key));
}

}  // namespace helmcal::hardware::config_yaml

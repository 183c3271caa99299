#include "sequencer/yaml_fields.hpp"

#include <cmath>

namespace helmcal::sequencer {

YamlFields::YamlFields(std::string file, YAML::Node node, std::string what,
                       std::initializer_list<const char*> allowed)
    : file_(std::move(file)), node_(std::move(node)), what_(std::move(what)), allowed_(allowed.begin(), allowed.end()) {
  if (!node_ || node_.IsNull()) return;
  if (!node_.IsMap()) throw error_at(node_, what_ + " must be a mapping of keys (allowed: " + allowed_list() + ")");
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (const auto& a : allowed_) known = known || a == key;
    if (!known) {
      throw error_at(kv.first, what_ + ": unknown key '" + key + "' (allowed: " + allowed_list() + ")");
    }
  }
}

std::string YamlFields::allowed_list() const {
  std::string out;
  for (const auto& a : allowed_) out += (out.empty() ? "" : ", ") + a;
  return out.empty() ? "none" : out;
}

InputError YamlFields::error_at(const YAML::Node& where, const std::string& what) const {
  return yaml_error(file_, where, what);
}

YAML::Node YamlFields::present(const char* key) const {
  if (!node_ || !node_.IsMap()) return YAML::Node();
  const YAML::Node& map = node_;  // const: a lookup must not insert the key
  YAML::Node v = map[key];
  if (!v.IsDefined() || v.IsNull()) return YAML::Node();
  return v;
}

YAML::Node YamlFields::at(const char* key) const {
  const YAML::Node& map = node_;
  return map[key];
}

std::optional<double> YamlFields::number(const char* key) {
  YAML::Node v = present(key);
  if (v.IsNull()) return std::nullopt;
  double out = 0.0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, out) || !std::isfinite(out)) {
    throw error_at(v, what_ + "." + key + " must be a number (got '" + (v.IsScalar() ? v.Scalar() : "a list or map") + "')");
  }
  return out;
}

std::optional<double> YamlFields::positive(const char* key) {
  auto v = number(key);
  if (v && !(*v > 0.0)) throw error_at(at(key), what_ + "." + key + " must be greater than 0 (got " + at(key).Scalar() + ")");
  return v;
}

std::optional<double> YamlFields::non_negative(const char* key) {
  auto v = number(key);
  if (v && *v < 0.0) throw error_at(at(key), what_ + "." + key + " must not be negative (got " + at(key).Scalar() + ")");
  return v;
}

std::optional<long> YamlFields::integer(const char* key, long min_value) {
  YAML::Node v = present(key);
  if (v.IsNull()) return std::nullopt;
  long out = 0;
  if (!v.IsScalar() || !YAML::convert<long>::decode(v, out)) {
    throw error_at(v, what_ + "." + key + " must be a whole number (got '" + (v.IsScalar() ? v.Scalar() : "a list or map") + "')");
  }
  if (out < min_value) {
    throw error_at(v, what_ + "." + key + " must be at least " + std::to_string(min_value) + " (got " + v.Scalar() + ")");
  }
  return out;
}

std::optional<bool> YamlFields::boolean(const char* key) {
  YAML::Node v = present(key);
  if (v.IsNull()) return std::nullopt;
  bool out = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, out)) {
    throw error_at(v, what_ + "." + key + " must be true or false (got '" + (v.IsScalar() ? v.Scalar() : "a list or map") + "')");
  }
  return out;
}

std::optional<std::string> YamlFields::text(const char* key) {
  YAML::Node v = present(key);
  if (v.IsNull()) return std::nullopt;
  if (!v.IsScalar()) throw error_at(v, what_ + "." + key + " must be text, not a list or map");
  return v.Scalar();
}

std::optional<hardware::Vec3> YamlFields::vec3(const char* key) {
  YAML::Node v = present(key);
  if (v.IsNull()) return std::nullopt;
  hardware::Vec3 out;
  if (!v.IsSequence() || v.size() != 3) throw error_at(v, what_ + "." + key + " must be a list of three numbers [x, y, z]");
  for (int i = 0; i < 3; ++i) {
    if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], out(i)) || !std::isfinite(out(i))) {
      throw error_at(v[i], what_ + "." + key + "[" + std::to_string(i) + "] must be a number");
    }
  }
  return out;
}

std::optional<std::vector<hardware::Vec3>> YamlFields::vec3_list(const char* key) {
  YAML::Node v = present(key);
  if (v.IsNull()) return std::nullopt;
  if (!v.IsSequence()) throw error_at(v, what_ + "." + key + " must be a list of [x, y, z] vectors");
  std::vector<hardware::Vec3> out;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const YAML::Node item = v[k];
    hardware::Vec3 vec;
    if (!item.IsSequence() || item.size() != 3) {
      throw error_at(item, what_ + "." + key + "[" + std::to_string(k) + "] must be a list of three numbers [x, y, z]");
    }
    for (int i = 0; i < 3; ++i) {
      if (!item[i].IsScalar() || !YAML::convert<double>::decode(item[i], vec(i)) || !std::isfinite(vec(i))) {
        throw error_at(item[i], what_ + "." + key + "[" + std::to_string(k) + "][" + std::to_string(i) + "] must be a number");
      }
    }
    out.push_back(vec);
  }
  return out;
}

std::optional<std::vector<std::string>> YamlFields::text_list(const char* key) {
  YAML::Node v = present(key);
  if (v.IsNull()) return std::nullopt;
  if (!v.IsSequence()) throw error_at(v, what_ + "." + key + " must be a list");
  std::vector<std::string> out;
  for (const auto& item : v) {
    if (!item.IsScalar()) throw error_at(item, what_ + "." + key + " must be a list of names");
    out.push_back(item.Scalar());
  }
  return out;
}

std::optional<std::string> YamlFields::choice(const char* key, std::initializer_list<const char*> choices) {
  auto v = text(key);
  if (!v) return v;
  std::string list;
  for (const char* c : choices) {
    if (*v == c) return v;
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  throw error_at(at(key), what_ + "." + key + " must be one of " + list + " (got '" + *v + "')");
}

}  // namespace helmcal::sequencer

#pragma once
// Strict reading of one YAML mapping: unknown keys and wrong types are InputErrors that name
// file:line:column and the dotted key, so an operator's typo never passes silently.
#include <algorithm>
#include <initializer_list>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/yaml_error.hpp"

namespace helmcal::hardware {

class YamlFields {
 public:
  YamlFields(const YAML::Node& node, std::string file, std::string section)
      : node_(node), file_(std::move(file)), section_(std::move(section)) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) {
      throw yaml_error(file_, node_, section_ + " must be a mapping of keys to values");
    }
  }

  void allow_only(std::initializer_list<const char*> keys) const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) throw yaml_error(file_, kv.first, "keys of " + section_ + " must be plain names");
      const std::string key = kv.first.Scalar();
      if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
        std::string list;
        for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
        throw yaml_error(file_, kv.first, "unknown key " + name(key) + " (known keys: " + list + ")");
      }
    }
  }

  bool has(const char* key) const { return node_ && node_.IsMap() && node_[key]; }
  YAML::Node get(const char* key) const { return has(key) ? node_[key] : YAML::Node(); }

  template <class T>
  void read(const char* key, T& out, const char* what) const {
    if (!has(key)) return;
    const YAML::Node v = node_[key];
    try {
      if (!v.IsScalar()) throw YAML::Exception(v.Mark(), "not a scalar");
      out = v.as<T>();
    } catch (const YAML::Exception&) {
      throw yaml_error(file_, v, name(key) + " must be " + what + " (got '" + scalar_text(v) + "')");
    }
  }

  [[noreturn]] void fail(const char* key, const std::string& what) const {
    throw yaml_error(file_, has(key) ? node_[key] : node_, name(key) + " " + what);
  }

  std::string name(const std::string& key) const { return section_.empty() ? key : section_ + "." + key; }
  const std::string& file() const { return file_; }

 private:
  static std::string scalar_text(const YAML::Node& v) {
    return v.IsScalar() ? v.Scalar() : (v.IsSequence() ? "a list" : v.IsMap() ? "a mapping" : "nothing");
  }

  YAML::Node node_;
  std::string file_;
  std::string section_;
};

}  // namespace helmcal::hardware

#pragma once
// Reading one YAML mapping as typed fields, with messages that point at file:line:column and
// list the keys that are allowed. Internal to the procedure loader.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/yaml_error.hpp"
#include "hardware/units.hpp"

namespace helmcal::sequencer {

class YamlFields {
 public:
  // `what` names the mapping in messages ("sweep", "metadata"). A null node reads as empty.
  YamlFields(std::string file, YAML::Node node, std::string what, std::initializer_list<const char*> allowed);

  std::optional<double> number(const char* key);
  std::optional<double> positive(const char* key);       // > 0
  std::optional<double> non_negative(const char* key);   // >= 0
  std::optional<long> integer(const char* key, long min_value);
  std::optional<bool> boolean(const char* key);
  std::optional<std::string> text(const char* key);
  std::optional<hardware::Vec3> vec3(const char* key);
  std::optional<std::vector<hardware::Vec3>> vec3_list(const char* key);
  std::optional<std::vector<std::string>> text_list(const char* key);
  // A text value that must be one of `choices`.
  std::optional<std::string> choice(const char* key, std::initializer_list<const char*> choices);

  // The value under key (undefined when absent), for messages and custom checks.
  YAML::Node node(const char* key) const { return at(key); }
  InputError error_at(const YAML::Node& where, const std::string& what) const;
  const std::string& file() const { return file_; }

 private:
  YAML::Node at(const char* key) const;
  YAML::Node present(const char* key) const;  // null Node when absent or explicitly null
  std::string allowed_list() const;

  std::string file_;
  YAML::Node node_;
  std::string what_;
  std::vector<std::string> allowed_;
};

}  // namespace helmcal::sequencer

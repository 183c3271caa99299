#pragma once
// The one reader of YAML input (lab configs, presets, the simulated lab's sections, procedures).
// Every refusal is an InputError "file:line:column: what, and what to write instead", pointing at
// the offending key or value (not at its section), naming the dotted key and, where the key's
// name carries a unit (settle_s, field_ut, max_current_a), the unit.
//
//   const yaml::Section f(file, node, "supply.limits", {"max_current_a", "max_slew_a_per_s"});
//   f.read("max_current_a", limits.max_current_a);            // keeps the default when absent
//   if (auto v = f.positive("max_slew_a_per_s")) slew = *v;   // > 0, or InputError
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.hpp"

namespace helmcal::yaml {

using Triple = std::array<double, 3>;

// "lab.yaml:12:5" (1-based, as editors count), or the file alone when the node has no mark.
std::string location(const std::string& file, const YAML::Node& node);
InputError error(const std::string& file, const YAML::Node& node, const std::string& what);
// What a value is, for "(got ...)": its text, or "a list", "a map", "nothing".
std::string describe(const YAML::Node& node);
// The unit a key's name carries ("settle_s" -> "s", "matrix_ut_per_a" -> "uT/A"), or "".
std::string unit_of(std::string_view key);
// "a, b, c"
std::string join(const std::vector<std::string>& names);

// Parses YAML text; a syntax error is an InputError "file:line:column: not valid YAML: ...".
YAML::Node parse_text(const std::string& text, const std::string& file);
// Reads and parses a file; an unreadable file is "file: cannot read <what>; <hint>".
YAML::Node parse_file(const std::string& path, const std::string& what, const std::string& hint);

// One value outside a mapping (a list item, a map key). `name` is its dotted name for messages.
double as_number(const std::string& file, const YAML::Node& node, const std::string& name,
                 std::string_view unit = {});
long long as_integer(const std::string& file, const YAML::Node& node, const std::string& name,
                     std::string_view unit = {});
bool as_boolean(const std::string& file, const YAML::Node& node, const std::string& name);
std::string as_text(const std::string& file, const YAML::Node& node, const std::string& name);
Triple as_triple(const std::string& file, const YAML::Node& node, const std::string& name,
                 std::string_view unit = {});

// One YAML mapping read as typed fields. A null or absent node reads as an empty mapping, so
// optional sections need no special case; anything else that is not a mapping is refused.
class Section {
 public:
  // `path` is the dotted name of the mapping in messages ("supply.limits"); "" is the top level.
  Section(std::string file, YAML::Node node, std::string path);
  // Also refuses every key not in `allowed`, listing the allowed ones.
  Section(std::string file, YAML::Node node, std::string path, std::initializer_list<std::string_view> allowed);

  void allow_only(std::initializer_list<std::string_view> allowed) const;
  void allow_only(const std::vector<std::string_view>& allowed) const;

  // Present in the mapping (a key given with no value counts: its reader refuses "nothing").
  bool has(std::string_view key) const;
  // The value under `key`, or an undefined node; never inserts the key.
  YAML::Node get(std::string_view key) const;
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  // "supply.limits.max_current_a"
  std::string name(std::string_view key) const;
  // A nested mapping, read the same way (the first leaves the key check to its reader).
  Section child(std::string_view key) const;
  Section child(std::string_view key, std::initializer_list<std::string_view> allowed) const;

  // Each returns nullopt when the key is absent and refuses a value of the wrong type or range.
  std::optional<double> number(std::string_view key) const;        // finite
  std::optional<double> positive(std::string_view key) const;      // > 0
  std::optional<double> non_negative(std::string_view key) const;  // >= 0
  std::optional<double> number_in(std::string_view key, double min, double max) const;  // min..max
  std::optional<long long> integer(std::string_view key, long long min = INT64_MIN,
                                   long long max = INT64_MAX) const;
  std::optional<bool> boolean(std::string_view key) const;
  std::optional<std::string> text(std::string_view key) const;
  // A text value that must be one of `choices` (an enum's names).
  std::optional<std::string> choice(std::string_view key, std::initializer_list<std::string_view> choices) const;
  std::optional<Triple> triple(std::string_view key) const;                    // [x, y, z]
  std::optional<std::vector<Triple>> triple_list(std::string_view key) const;  // [[x, y, z], ...]
  std::optional<std::vector<std::string>> text_list(std::string_view key) const;
  // Three rows [[..], [..], [..]], or a diagonal [kx, ky, kz].
  std::optional<std::array<Triple, 3>> matrix3(std::string_view key) const;

  // Assign `out` when the key is present, keep it otherwise (layered configs: a preset, then
  // the inline section). Integers are range-checked against the target type.
  void read(std::string_view key, double& out) const;
  void read(std::string_view key, int& out) const;
  void read(std::string_view key, long long& out) const;
  void read(std::string_view key, std::uint64_t& out) const;
  void read(std::string_view key, bool& out) const;
  void read(std::string_view key, std::string& out) const;
  // For Eigen vectors and matrices (hardware::Vec3, Mat3), kept generic so this module needs no Eigen.
  template <class Vec>
  void read_vec3(std::string_view key, Vec& out) const {
    if (auto t = triple(key)) out = Vec((*t)[0], (*t)[1], (*t)[2]);
  }
  template <class Mat>
  void read_mat3(std::string_view key, Mat& out) const {
    if (auto m = matrix3(key)) {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out(r, c) = (*m)[r][c];
    }
  }

  // "file:line:column: <name(key)> <what>", at the key's value (at the section when absent).
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  InputError error_at(const YAML::Node& where, const std::string& what) const;

 private:
  // The value under a present key. A key written with no value is refused at the key (a null
  // value's position is wherever the next line starts): "<name> has no value: write <expected>".
  YAML::Node value(std::string_view key, const std::string& expected) const;
  YAML::Node key_node(std::string_view key) const;

  std::string file_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace helmcal::yaml

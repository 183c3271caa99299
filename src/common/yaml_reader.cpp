#include "common/yaml_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace helmcal::yaml {

namespace {

// " in uT", or nothing when the key carries no unit.
std::string in_unit(std::string_view unit) { return unit.empty() ? std::string() : fmt::format(" in {}", unit); }

// "-1 s": the value as written, with its unit.
std::string with_unit(const std::string& text, std::string_view unit) {
  return unit.empty() ? text : fmt::format("{} {}", text, unit);
}

// A range bound as people write it: 0.5, 3, 1000 (no trailing zeros).
std::string bound(double v) { return fmt::format("{}", v); }

}  // namespace

std::string location(const std::string& file, const YAML::Node& node) {
  // An absent key's node has no mark (and yaml-cpp throws when asked for it).
  if (!node.IsDefined()) return file;
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return file;
  return fmt::format("{}:{}:{}", file, mark.line + 1, mark.column + 1);
}

InputError error(const std::string& file, const YAML::Node& node, const std::string& what) {
  return InputError(fmt::format("{}: {}", location(file, node), what));
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "a list";
  return "a map";
}

std::string unit_of(std::string_view key) {
  // Longest suffix first: "max_slew_a_per_s" is A/s, not s.
  static constexpr std::pair<std::string_view, std::string_view> kSuffixes[] = {
      {"ut_per_a", "uT/A"}, {"a_per_s", "A/s"},   {"a_per_count", "A per count"}, {"ms_per_count", "ms per count"},
      {"lsb_per_gauss", "LSB/gauss"}, {"ut", "uT"}, {"ms", "ms"}, {"hz", "Hz"}, {"ohm", "ohm"},
      {"s", "s"},           {"a", "A"},
  };
  for (const auto& [suffix, unit] : kSuffixes) {
    if (key == suffix) return std::string(unit);
    if (key.size() > suffix.size() && key.substr(key.size() - suffix.size()) == suffix &&
        key[key.size() - suffix.size() - 1] == '_') {
      return std::string(unit);
    }
  }
  return "";
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

YAML::Node parse_text(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}: not valid YAML: {}", file, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

YAML::Node parse_file(const std::string& path, const std::string& what, const std::string& hint) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read {}; {}", path, what, hint));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_text(text.str(), path);
}

double as_number(const std::string& file, const YAML::Node& node, const std::string& name, std::string_view unit) {
  double v = 0.0;
  if (!node.IsDefined() || !node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    throw error(file, node, fmt::format("{} must be a finite number{} (got '{}')", name, in_unit(unit), describe(node)));
  }
  return v;
}

long long as_integer(const std::string& file, const YAML::Node& node, const std::string& name, std::string_view unit) {
  long long v = 0;
  if (!node.IsDefined() || !node.IsScalar() || !YAML::convert<long long>::decode(node, v)) {
    const std::string of = unit.empty() ? std::string() : fmt::format(" of {}", unit);
    throw error(file, node, fmt::format("{} must be a whole number{} (got '{}')", name, of, describe(node)));
  }
  return v;
}

bool as_boolean(const std::string& file, const YAML::Node& node, const std::string& name) {
  bool v = false;
  if (!node.IsDefined() || !node.IsScalar() || !YAML::convert<bool>::decode(node, v)) {
    throw error(file, node, fmt::format("{} must be true or false (got '{}')", name, describe(node)));
  }
  return v;
}

std::string as_text(const std::string& file, const YAML::Node& node, const std::string& name) {
  if (!node.IsDefined() || !node.IsScalar()) throw error(file, node, fmt::format("{} must be text (got {})", name, describe(node)));
  return node.Scalar();
}

Triple as_triple(const std::string& file, const YAML::Node& node, const std::string& name, std::string_view unit) {
  if (!node.IsDefined() || !node.IsSequence() || node.size() != 3) {
    throw error(file, node, fmt::format("{} must be a list of three numbers [x, y, z]{}", name, in_unit(unit)));
  }
  Triple out{};
  for (std::size_t i = 0; i < 3; ++i) out[i] = as_number(file, node[i], fmt::format("{}[{}]", name, i), unit);
  return out;
}

Section::Section(std::string file, YAML::Node node, std::string path)
    : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {
  if (!node_.IsDefined() || node_.IsNull() || node_.IsMap()) return;
  throw error(file_, node_, fmt::format("{} must be a map of key: value (got {})",
                                        path_.empty() ? std::string("the file") : path_, describe(node_)));
}

Section::Section(std::string file, YAML::Node node, std::string path, std::initializer_list<std::string_view> allowed)
    : Section(std::move(file), std::move(node), std::move(path)) {
  allow_only(allowed);
}

void Section::allow_only(std::initializer_list<std::string_view> allowed) const {
  allow_only(std::vector<std::string_view>(allowed));
}

void Section::allow_only(const std::vector<std::string_view>& allowed) const {
  if (!node_.IsDefined() || !node_.IsMap()) return;
  const std::string where = path_.empty() ? std::string("the top level") : path_;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) throw error(file_, kv.first, fmt::format("keys of {} must be plain names", where));
    const std::string key = kv.first.Scalar();
    bool known = false;
    std::vector<std::string> names;
    for (std::string_view a : allowed) {
      known = known || key == a;
      names.emplace_back(a);
    }
    if (!known) {
      throw error(file_, kv.first,
                  fmt::format("unknown key '{}' in {}; allowed: {}", key, where, names.empty() ? "none" : join(names)));
    }
  }
}

bool Section::has(std::string_view key) const { return get(key).IsDefined(); }

YAML::Node Section::get(std::string_view key) const {
  if (!node_.IsDefined() || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  // A lookup through a const node: yaml-cpp's non-const operator[] would insert the key.
  const YAML::Node& map = node_;
  return map[std::string(key)];
}

std::string Section::name(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

Section Section::child(std::string_view key) const { return Section(file_, get(key), name(key)); }

Section Section::child(std::string_view key, std::initializer_list<std::string_view> allowed) const {
  return Section(file_, get(key), name(key), allowed);
}

std::optional<double> Section::number(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return as_number(file_, value(key, "a finite number" + in_unit(unit_of(key))), name(key), unit_of(key));
}

std::optional<double> Section::positive(std::string_view key) const {
  auto v = number(key);
  if (v && !(*v > 0.0)) {
    fail(key, fmt::format("must be greater than 0 (got {})", with_unit(get(key).Scalar(), unit_of(key))));
  }
  return v;
}

std::optional<double> Section::non_negative(std::string_view key) const {
  auto v = number(key);
  if (v && *v < 0.0) fail(key, fmt::format("must not be negative (got {})", with_unit(get(key).Scalar(), unit_of(key))));
  return v;
}

std::optional<double> Section::number_in(std::string_view key, double min, double max) const {
  auto v = number(key);
  if (v && !(*v >= min && *v <= max)) {
    const std::string unit = unit_of(key);
    fail(key, fmt::format("must be {}..{}{} (got {})", bound(min), bound(max), unit.empty() ? "" : " " + unit,
                          get(key).Scalar()));
  }
  return v;
}

std::optional<long long> Section::integer(std::string_view key, long long min, long long max) const {
  if (!has(key)) return std::nullopt;
  const std::string unit = unit_of(key);
  const long long v = as_integer(file_, value(key, "a whole number"), name(key), unit);
  if (v < min || v > max) {
    const std::string u = unit.empty() ? "" : " " + unit;
    if (max == INT64_MAX) {
      fail(key, fmt::format("must be at least {}{} (got {})", min, u, get(key).Scalar()));
    }
    if (min == INT64_MIN) fail(key, fmt::format("must be at most {}{} (got {})", max, u, get(key).Scalar()));
    fail(key, fmt::format("must be {}..{}{} (got {})", min, max, u, get(key).Scalar()));
  }
  return v;
}

std::optional<bool> Section::boolean(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return as_boolean(file_, value(key, "true or false"), name(key));
}

std::optional<std::string> Section::text(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return as_text(file_, value(key, "a text"), name(key));
}

std::optional<std::string> Section::choice(std::string_view key, std::initializer_list<std::string_view> choices) const {
  auto v = text(key);
  if (!v) return v;
  std::vector<std::string> names;
  for (std::string_view c : choices) {
    if (*v == c) return v;
    names.emplace_back(c);
  }
  fail(key, fmt::format("must be one of {} (got '{}')", join(names), *v));
}

std::optional<Triple> Section::triple(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return as_triple(file_, value(key, "[x, y, z]"), name(key), unit_of(key));
}

std::optional<std::vector<Triple>> Section::triple_list(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  const YAML::Node list = value(key, "a list of [x, y, z]");
  const std::string unit = unit_of(key);
  if (!list.IsSequence()) fail(key, fmt::format("must be a list of [x, y, z] vectors{}", in_unit(unit)));
  std::vector<Triple> out;
  for (std::size_t k = 0; k < list.size(); ++k) out.push_back(as_triple(file_, list[k], fmt::format("{}[{}]", name(key), k), unit));
  return out;
}

std::optional<std::vector<std::string>> Section::text_list(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  const YAML::Node list = value(key, "a list");
  if (!list.IsSequence()) fail(key, "must be a list");
  std::vector<std::string> out;
  for (std::size_t k = 0; k < list.size(); ++k) out.push_back(as_text(file_, list[k], fmt::format("{}[{}]", name(key), k)));
  return out;
}

std::optional<std::array<Triple, 3>> Section::matrix3(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  const YAML::Node m = value(key, "three rows or a diagonal");
  const std::string unit = unit_of(key);
  std::array<Triple, 3> out{};
  if (m.IsSequence() && m.size() == 3 && m[0].IsScalar()) {
    const Triple d = as_triple(file_, m, name(key), unit);
    for (int i = 0; i < 3; ++i) out[i][i] = d[i];
    return out;
  }
  if (!m.IsSequence() || m.size() != 3) {
    fail(key, fmt::format("must be three rows [[kxx, kxy, kxz], [kyx, kyy, kyz], [kzx, kzy, kzz]] or a diagonal "
                          "[kx, ky, kz]{}",
                          in_unit(unit)));
  }
  for (std::size_t r = 0; r < 3; ++r) out[r] = as_triple(file_, m[r], fmt::format("{}[{}]", name(key), r), unit);
  return out;
}

void Section::read(std::string_view key, double& out) const {
  if (auto v = number(key)) out = *v;
}

void Section::read(std::string_view key, int& out) const {
  if (auto v = integer(key, std::numeric_limits<int>::min(), std::numeric_limits<int>::max())) out = static_cast<int>(*v);
}

void Section::read(std::string_view key, long long& out) const {
  if (auto v = integer(key)) out = *v;
}

void Section::read(std::string_view key, std::uint64_t& out) const {
  // Seeds: yaml-cpp reads the full unsigned range, which long long does not hold.
  if (!has(key)) return;
  const YAML::Node v = value(key, "a whole number 0 or more");
  std::uint64_t n = 0;
  if (!v.IsScalar() || !YAML::convert<std::uint64_t>::decode(v, n) || (!v.Scalar().empty() && v.Scalar()[0] == '-')) {
    fail(key, fmt::format("must be a whole number 0 or more (got '{}')", describe(v)));
  }
  out = n;
}

void Section::read(std::string_view key, bool& out) const {
  if (auto v = boolean(key)) out = *v;
}

void Section::read(std::string_view key, std::string& out) const {
  if (auto v = text(key)) out = *v;
}

void Section::fail(std::string_view key, const std::string& what) const {
  const YAML::Node at = !has(key) ? node_ : get(key).IsNull() ? key_node(key) : get(key);
  throw error(file_, at, fmt::format("{} {}", name(key), what));
}

YAML::Node Section::key_node(std::string_view key) const {
  for (const auto& kv : node_) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.first;
  }
  return node_;
}

YAML::Node Section::value(std::string_view key, const std::string& expected) const {
  const YAML::Node v = get(key);
  if (v.IsNull()) throw error(file_, key_node(key), fmt::format("{} has no value: write {}", name(key), expected));
  return v;
}

InputError Section::error_at(const YAML::Node& where, const std::string& what) const { return error(file_, where, what); }

}  // namespace helmcal::yaml

#include "hardware/modbus/supply_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "common/data_files.hpp"
#include "common/yaml_reader.hpp"
#include "hardware/modbus/register_codec.hpp"

namespace helmcal::hardware {

namespace {

// Every layer (a preset, then the inline section) is parsed into the same struct, so a key given
// later overrides the earlier one at any depth and a key not given keeps what was there.

void read_ms(const yaml::Section& f, const char* key, std::chrono::milliseconds& out) {
  if (auto ms = f.integer(key, 0)) out = std::chrono::milliseconds(*ms);
}

void read_u16(const yaml::Section& f, const char* key, std::uint16_t& out) {
  if (auto v = f.integer(key, 0, 0xFFFF)) out = static_cast<std::uint16_t>(*v);
}

void parse_ref(const yaml::Section& f, RegisterRef& ref) {
  f.read("link", ref.link);
  f.read("unit_id", ref.unit_id);
  if (auto t = f.choice("table", {"holding", "input", "coil", "discrete_input"})) ref.table = *parse_register_table(*t);
  f.read("address", ref.address);
}

void parse_scaled(const yaml::Section& f, ScaledRegister& reg) {
  f.allow_only({"link", "unit_id", "table", "address", "type", "word_order", "scale_a_per_count", "write_multiple"});
  parse_ref(f, reg.ref);
  if (auto t = f.choice("type", {"int16", "uint16", "int32", "uint32", "float32"})) reg.type = *parse_value_type(*t);
  // high_first is ABCD (the Modbus convention), low_first CDAB.
  if (auto o = f.choice("word_order", {"high_first", "low_first"})) reg.word_order = *parse_word_order(*o);
  f.read("scale_a_per_count", reg.scale_a_per_count);
  f.read("write_multiple", reg.write_multiple);
}

void parse_switch(const yaml::Section& f, SwitchRegister& reg, const char* on_key, const char* off_key) {
  f.allow_only({"link", "unit_id", "table", "address", on_key, off_key});
  parse_ref(f, reg.ref);
  read_u16(f, on_key, reg.on_value);
  read_u16(f, off_key, reg.off_value);
}

void parse_status(const yaml::Section& f, StatusRegister& reg) {
  f.allow_only({"link", "unit_id", "table", "address", "faults"});
  parse_ref(f, reg.ref);
  if (f.has("faults")) {
    const yaml::Section faults = f.child("faults");
    reg.faults.clear();
    for (const auto& entry : faults.node()) {
      const long long bit = yaml::as_integer(f.file(), entry.first, faults.path() + " key");
      if (bit < 0 || bit > 15) throw faults.error_at(entry.first, faults.path() + ": bit numbers are 0..15");
      reg.faults.push_back({static_cast<int>(bit), yaml::as_text(f.file(), entry.second, faults.name(std::to_string(bit)))});
    }
  }
}

// `expect: [60060, {min: 60061, max: 60064}]`: single values and inclusive ranges.
void parse_identify(const yaml::Section& f, IdentifyRegister& reg) {
  f.allow_only({"link", "unit_id", "table", "address", "expect", "name", "serial_number", "firmware"});
  parse_ref(f, reg.ref);
  f.read("name", reg.name);
  // `serial_number: {address: 1}` and `firmware: {address: 3, scale: 0.01}`: on the unit and
  // table of the model id.
  if (f.has("serial_number")) {
    const yaml::Section sn = f.child("serial_number", {"address"});
    if (auto a = sn.integer("address", 0, 0xFFFE)) reg.serial_number_address = static_cast<int>(*a);
  }
  if (f.has("firmware")) {
    const yaml::Section fw = f.child("firmware", {"address", "scale"});
    if (auto a = fw.integer("address", 0, 0xFFFF)) reg.firmware_address = static_cast<int>(*a);
    if (auto v = fw.positive("scale")) reg.firmware_scale = *v;
  }
  if (!f.has("expect")) return;
  const YAML::Node list = f.get("expect");
  const std::string where = f.name("expect");
  if (!list.IsSequence() || list.size() == 0) {
    throw f.error_at(list, where + " must be a list of accepted values or {min, max} ranges, e.g. [60062, {min: 60060, max: 60064}]");
  }
  reg.expect.clear();
  for (const auto& item : list) {
    if (item.IsMap()) {
      const yaml::Section range(f.file(), item, where, {"min", "max"});
      const auto lo = range.integer("min", 0, 0xFFFF);
      const auto hi = range.integer("max", 0, 0xFFFF);
      if (!lo || !hi || *hi < *lo) throw f.error_at(item, where + ": a range needs min and max (0..65535), min <= max");
      reg.expect.push_back({static_cast<long>(*lo), static_cast<long>(*hi)});
    } else {
      const long long v = yaml::as_integer(f.file(), item, where);
      if (v < 0 || v > 0xFFFF) throw f.error_at(item, where + ": values are 0..65535 (one register)");
      reg.expect.push_back({static_cast<long>(v), static_cast<long>(v)});
    }
  }
}

// `polarity: null` (or `status: null`) removes what a preset defined.
template <typename T, typename Parse>
void parse_optional(const yaml::Section& parent, const char* key, std::optional<T>& out, Parse parse) {
  if (!parent.has(key)) return;
  const YAML::Node node = parent.get(key);
  if (node.IsNull()) {
    out.reset();
    return;
  }
  if (!out) out.emplace();
  parse(yaml::Section(parent.file(), node, parent.name(key)), *out);
}

void parse_channel(const yaml::Section& f, ChannelMap& ch) {
  f.allow_only({"link", "unit_id", "setpoint", "readback", "output_enable", "polarity", "status", "identify"});
  f.read("link", ch.link);
  f.read("unit_id", ch.unit_id);
  if (f.has("setpoint")) parse_scaled(f.child("setpoint"), ch.setpoint);
  if (f.has("readback")) parse_scaled(f.child("readback"), ch.readback);
  if (f.has("output_enable")) {
    parse_switch(f.child("output_enable"), ch.output_enable, "on", "off");
  }
  parse_optional(f, "polarity", ch.polarity,
                 [](const yaml::Section& s, SwitchRegister& r) { parse_switch(s, r, "reversed", "normal"); });
  parse_optional(f, "status", ch.status, [](const yaml::Section& s, StatusRegister& r) { parse_status(s, r); });
  parse_optional(f, "identify", ch.identify, [](const yaml::Section& s, IdentifyRegister& r) { parse_identify(s, r); });
}

void parse_link(const yaml::Section& f, ModbusLinkConfig& link) {
  f.allow_only({"type", "host", "port", "device", "baud", "parity", "data_bits", "stop_bits", "response_timeout_ms",
                "retries", "reconnect_attempts", "reconnect_backoff_ms", "reconnect_backoff_max_ms",
                "max_requests_per_s"});
  if (auto t = f.choice("type", {"tcp", "rtu"})) {
    link.kind = *t == "tcp" ? ModbusLinkConfig::Kind::tcp : ModbusLinkConfig::Kind::rtu;
  }
  f.read("host", link.tcp.host);
  f.read("port", link.tcp.port);
  f.read("device", link.rtu.device);
  f.read("baud", link.rtu.baud);
  if (auto v = f.choice("parity", {"N", "E", "O"})) link.rtu.parity = (*v)[0];
  f.read("data_bits", link.rtu.data_bits);
  f.read("stop_bits", link.rtu.stop_bits);
  read_ms(f, "response_timeout_ms", link.response_timeout);
  f.read("retries", link.retries);
  f.read("reconnect_attempts", link.reconnect_attempts);
  read_ms(f, "reconnect_backoff_ms", link.reconnect_backoff);
  read_ms(f, "reconnect_backoff_max_ms", link.reconnect_backoff_max);
  f.read("max_requests_per_s", link.max_requests_per_s);
}

// `links: {x: {...}, y: {...}}`: each name its own link section, merged over what a preset gave.
void parse_links(const yaml::Section& f, std::map<std::string, ModbusLinkConfig>& links) {
  for (const auto& entry : f.node()) {
    const std::string name = yaml::as_text(f.file(), entry.first, f.path() + " key");
    if (name.empty() || name == kDefaultLink) {
      throw f.error_at(entry.first, f.path() + ": '" + name + "' is not a link name here; the default link is supply.link");
    }
    parse_link(f.child(name.c_str()), links[name]);
  }
}

void parse_watchdog(const yaml::Section& f, SupplyWatchdog& wd) {
  f.allow_only({"link", "unit_id", "table", "address", "timeout_ms", "ms_per_count"});
  parse_ref(f, wd.ref);
  read_ms(f, "timeout_ms", wd.timeout);
  f.read("ms_per_count", wd.ms_per_count);
}

// One layer: a preset file or the inline section (only the inline one may name a preset).
void parse_layer(const YAML::Node& node, SupplyConfig& c, const std::string& file, bool inline_section) {
  const yaml::Section f = inline_section
                              ? yaml::Section(file, node, "supply",
                                              {"name", "link", "links", "limits", "ramp_step_ms", "settle_timeout_ms",
                                               "poll_interval_ms", "readback_settle_ms", "block_reads", "register_map", "channel_defaults",
                                               "channels", "watchdog", "guardian"})
                              : yaml::Section(file, node, "supply",
                                              {"description", "name", "link", "links", "limits", "ramp_step_ms",
                                               "settle_timeout_ms", "poll_interval_ms", "readback_settle_ms",
                                               "block_reads", "channel_defaults",
                                               "channels", "watchdog"});
  f.read("name", c.name);
  if (inline_section) {
    if (auto v = f.choice("guardian", {"auto", "always", "never"})) {
      c.guardian = *v == "always" ? GuardianPolicy::always
                   : *v == "never" ? GuardianPolicy::never
                                   : GuardianPolicy::automatic;
    }
  }
  if (f.has("link")) parse_link(f.child("link"), c.link);
  if (f.has("links")) parse_links(f.child("links"), c.links);
  if (f.has("limits")) {
    const yaml::Section limits = f.child("limits", {"max_current_a", "max_slew_a_per_s", "readback_tolerance_a"});
    limits.read("max_current_a", c.limits.max_current_a);
    limits.read("max_slew_a_per_s", c.limits.max_slew_a_per_s);
    limits.read("readback_tolerance_a", c.limits.readback_tolerance_a);
  }
  read_ms(f, "ramp_step_ms", c.ramp_step);
  read_ms(f, "settle_timeout_ms", c.settle_timeout);
  read_ms(f, "poll_interval_ms", c.poll_interval);
  read_ms(f, "readback_settle_ms", c.readback_settle);
  f.read("block_reads", c.block_reads);
  if (f.has("channel_defaults")) {
    for (auto& ch : c.channels) parse_channel(f.child("channel_defaults"), ch);
  }
  if (f.has("channels")) {
    const yaml::Section channels = f.child("channels", {"x", "y", "z"});
    for (int i = 0; i < 3; ++i) {
      if (channels.has(kAxisNames[i])) parse_channel(channels.child(kAxisNames[i]), c.channels[i]);
    }
  }
  if (f.has("watchdog")) {
    const YAML::Node n = f.get("watchdog");
    if (n.IsNull() || (n.IsScalar() && (n.Scalar() == "off" || n.Scalar() == "false"))) {
      c.watchdog.reset();
    } else {
      if (!c.watchdog) c.watchdog.emplace();
      parse_watchdog(f.child("watchdog"), *c.watchdog);
    }
  }
}

YAML::Node load_preset(const YAML::Node& ref_node, const std::string& file, const std::string& origin_path,
                       std::string& preset_path) {
  const std::string named = yaml::as_text(file, ref_node, "supply.register_map");
  const ResolvedFile found = resolve_config_file(file, named, origin_path);
  if (found.path.empty()) {
    throw yaml::error(file, ref_node,
                      "supply.register_map: preset '" + named + "' not found; looked for " + tried_text(found.tried) +
                          ". A relative path is taken from this file's folder, then from the installed share folder "
                          "(the presets ship in config/presets/): fix the name, or give an absolute path");
  }
  preset_path = found.path;
  return yaml::parse_file(preset_path, "the register map preset", "check that it is readable");
}

// A problem found in the whole config names its key first ("supply.limits.max_current_a must be
// > 0"): point at that key when the inline section gives it, else at the section.
YAML::Node node_of_problem(const YAML::Node& supply, const std::string& problem) {
  std::string dotted = problem.substr(0, problem.find_first_of(" :"));
  if (dotted.rfind("supply.", 0) != 0) return supply;
  dotted.erase(0, 7);
  YAML::Node at;
  at.reset(supply);
  for (std::size_t start = 0; start <= dotted.size();) {
    const std::size_t dot = std::min(dotted.find('.', start), dotted.size());
    if (!at.IsMap()) return supply;
    const yaml::Section here("", at, "");
    if (!here.has(dotted.substr(start, dot - start))) return supply;
    at.reset(here.get(dotted.substr(start, dot - start)));
    start = dot + 1;
  }
  return at;
}

int unit_of(const RegisterRef& r, const ChannelMap& ch) { return r.unit_id >= 0 ? r.unit_id : ch.unit_id; }

std::string link_name_of(const std::string& link) { return link.empty() ? kDefaultLink : link; }
std::string link_of(const RegisterRef& r, const ChannelMap& ch) { return link_name_of(r.link.empty() ? ch.link : r.link); }

std::string link_key(const std::string& name) {
  return name == kDefaultLink ? std::string("supply.link") : "supply.links." + name;
}

std::string defined_links(const SupplyConfig& c) {
  std::string out = kDefaultLink;
  for (const auto& [name, link] : c.links) out += ", " + name;
  return out;
}

std::optional<std::string> check_ref(const SupplyConfig& c, const RegisterRef& r, const ChannelMap& ch, int count,
                                     const std::string& what, std::initializer_list<RegisterTable> tables) {
  if (!r.present()) return what + " has no address: add " + what + ".address (docs/modbus.md)";
  if (r.address + count - 1 > 0xFFFF) return what + ".address must be 0..65535";
  const std::string link = link_of(r, ch);
  if (link != kDefaultLink && !c.links.count(link)) {
    return fmt::format("{}.link names '{}', which is not defined (links: {}): add supply.links.{} or fix the name",
                       r.link.empty() ? what.substr(0, what.rfind('.')) : what, link, defined_links(c), link);
  }
  const int unit = unit_of(r, ch);
  if (link_config(c, link).kind == ModbusLinkConfig::Kind::rtu) {
    if (unit < kRtuMinUnit || unit > kRtuMaxUnit) {
      return fmt::format("{}.unit_id must be {}..{} on the RTU link '{}' (got {}): 0 is the broadcast address, which "
                         "never answers, and libmodbus refuses ids over {}; set the unit's address in its menu",
                         what, kRtuMinUnit, kRtuMaxUnit, link, unit, kRtuMaxUnit);
    }
  } else if (unit < 0 || unit > 255) {
    return what + ".unit_id must be 0..255 (got " + std::to_string(unit) + ")";
  }
  bool ok = false;
  std::string names;
  for (auto t : tables) {
    ok = ok || t == r.table;
    names += (names.empty() ? "" : " or ") + std::string(to_string(t));
  }
  if (!ok) return what + ".table must be " + names + " (got " + std::string(to_string(r.table)) + ")";
  return std::nullopt;
}

std::optional<std::string> check_link(const ModbusLinkConfig& k, const std::string& p) {
  if (k.kind == ModbusLinkConfig::Kind::tcp) {
    if (k.tcp.host.empty()) return p + ".host is empty: give the supply's IP address";
    if (k.tcp.port < 1 || k.tcp.port > 65535) return p + ".port must be 1..65535";
  } else {
    if (k.rtu.device.empty()) return p + ".device is empty: give the serial port, e.g. /dev/ttyUSB0";
    if (k.rtu.baud <= 0) return p + ".baud must be > 0";
    if (k.rtu.data_bits < 5 || k.rtu.data_bits > 8) return p + ".data_bits must be 5..8";
    if (k.rtu.stop_bits < 1 || k.rtu.stop_bits > 2) return p + ".stop_bits must be 1 or 2";
  }
  if (k.response_timeout.count() <= 0) return p + ".response_timeout_ms must be > 0";
  if (k.retries < 0 || k.retries > 20) return p + ".retries must be 0..20";
  if (k.reconnect_attempts < 0 || k.reconnect_attempts > 20) return p + ".reconnect_attempts must be 0..20";
  if (k.reconnect_backoff_max < k.reconnect_backoff) return p + ".reconnect_backoff_max_ms must be >= reconnect_backoff_ms";
  if (!(k.max_requests_per_s >= 0) || !std::isfinite(k.max_requests_per_s))
    return p + ".max_requests_per_s must be >= 0 (0: unlimited)";
  return std::nullopt;
}

// Two links on one serial port would fight over it: the second open fails, or both read each
// other's replies. By-id paths are symlinks, so compare where they lead when they exist.
std::string serial_identity(const std::string& device) {
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(device, ec);
  return ec ? std::filesystem::path(device).lexically_normal().string() : canonical.string();
}

std::optional<std::string> check_links(const SupplyConfig& c) {
  const auto used = supply_links(c);
  std::map<std::string, std::string> by_device;
  for (const auto& l : used) {
    if (auto e = check_link(l.config, link_key(l.name))) return e;
    if (l.config.kind != ModbusLinkConfig::Kind::rtu) continue;
    const auto [it, fresh] = by_device.emplace(serial_identity(l.config.rtu.device), l.name);
    if (!fresh) {
      return fmt::format("{}.device: links '{}' and '{}' are both on {}; one serial port is one link: give each unit "
                         "its own port, or put units that share a bus on one link with different unit_id",
                         link_key(l.name), it->second, l.name, l.config.rtu.device);
    }
  }
  return std::nullopt;
}

std::optional<std::string> find_problem(const SupplyConfig& c) {
  const auto& l = c.limits;
  if (!(l.max_current_a > 0)) return std::string("supply.limits.max_current_a must be > 0");
  if (!(l.max_slew_a_per_s > 0)) return std::string("supply.limits.max_slew_a_per_s must be > 0");
  if (!(l.readback_tolerance_a > 0)) return std::string("supply.limits.readback_tolerance_a must be > 0");
  if (c.ramp_step.count() <= 0) return std::string("supply.ramp_step_ms must be > 0");
  if (c.settle_timeout.count() <= 0) return std::string("supply.settle_timeout_ms must be > 0");
  if (c.poll_interval.count() <= 0) return std::string("supply.poll_interval_ms must be > 0");
  for (int i = 0; i < 3; ++i) {
    const auto& ch = c.channels[i];
    const std::string link = link_name_of(ch.link);
    if (link != kDefaultLink && !c.links.count(link)) {
      return fmt::format("supply.channels.{}.link names '{}', which is not defined (links: {}): add supply.links.{} "
                         "or fix the name",
                         kAxisNames[i], link, defined_links(c), link);
    }
  }
  for (int i = 0; i < 3; ++i) {
    const auto& ch = c.channels[i];
    const std::string p = std::string("supply.channels.") + kAxisNames[i];
    if (auto e = check_ref(c, ch.setpoint.ref, ch, register_count(ch.setpoint.type), p + ".setpoint", {RegisterTable::holding}))
      return e;
    if (auto e = check_ref(c, ch.readback.ref, ch, register_count(ch.readback.type), p + ".readback",
                           {RegisterTable::holding, RegisterTable::input}))
      return e;
    if (auto e = check_ref(c, ch.output_enable.ref, ch, 1, p + ".output_enable", {RegisterTable::holding, RegisterTable::coil}))
      return e;
    if (ch.polarity) {
      if (auto e = check_ref(c, ch.polarity->ref, ch, 1, p + ".polarity", {RegisterTable::holding, RegisterTable::coil}))
        return e;
    }
    if (ch.status) {
      if (auto e = check_ref(c, ch.status->ref, ch, 1, p + ".status", {RegisterTable::holding, RegisterTable::input}))
        return e;
    }
    if (ch.identify) {
      if (auto e = check_ref(c, ch.identify->ref, ch, 1, p + ".identify", {RegisterTable::holding, RegisterTable::input}))
        return e;
      if (ch.identify->expect.empty()) return p + ".identify.expect is missing: list the accepted values";
    }
    for (const ScaledRegister* r : {&ch.setpoint, &ch.readback}) {
      if (!(r->scale_a_per_count > 0) || !std::isfinite(r->scale_a_per_count))
        return p + (r == &ch.setpoint ? ".setpoint" : ".readback") + ".scale_a_per_count must be > 0";
    }
    // The driver compares the readback with the current it asked for (modbus_coil_supply.cpp,
    // settle): the setpoint register rounds that to the nearest count, the readback register
    // rounds the current flowing to its own, so even a perfect supply reads back up to half a
    // count of each away. A tolerance below that can never be met.
    const auto half_count_a = [](const ScaledRegister& r) {
      return r.type == ValueType::float32 ? 0.0 : 0.5 * r.scale_a_per_count;
    };
    const double floor_a = half_count_a(ch.setpoint) + half_count_a(ch.readback);
    if (l.readback_tolerance_a < floor_a * (1 - 1e-9)) {
      return fmt::format("supply.limits.readback_tolerance_a {:g} A is finer than supply.channels.{} can resolve: "
                         "its setpoint counts in {:g} A and its readback in {:g} A, so a perfect supply reads back up "
                         "to {:g} A off the current asked for; set at least {:g} A (plus the supply's own accuracy, "
                         "from its datasheet)",
                         l.readback_tolerance_a, kAxisNames[i], ch.setpoint.scale_a_per_count,
                         ch.readback.scale_a_per_count, floor_a, floor_a);
    }
    // The limit must be representable, or the driver could never command it.
    const double counts = l.max_current_a / ch.setpoint.scale_a_per_count;
    const bool bipolar_register = !ch.polarity && is_signed(ch.setpoint.type);
    if (counts > max_counts(ch.setpoint.type) || (bipolar_register && -counts < min_counts(ch.setpoint.type))) {
      return p + ".setpoint: " + std::string(to_string(ch.setpoint.type)) + " at " +
             std::to_string(ch.setpoint.scale_a_per_count) + " A per count cannot hold supply.limits.max_current_a = " +
             std::to_string(l.max_current_a) + " A; lower the limit or fix the type/scale";
    }
  }
  if (c.watchdog) {
    const auto& w = *c.watchdog;
    if (auto e = check_ref(c, w.ref, c.channels[0], 1, "supply.watchdog", {RegisterTable::holding})) return e;
    if (!(w.ms_per_count > 0)) return std::string("supply.watchdog.ms_per_count must be > 0");
    if (w.timeout.count() / w.ms_per_count > 0xFFFF) return std::string("supply.watchdog.timeout_ms does not fit the register");
  }
  return check_links(c);
}

}  // namespace

bool needs_guardian(const SupplyConfig& config) {
  switch (config.guardian) {
    case GuardianPolicy::always:
      return true;
    case GuardianPolicy::never:
      return false;
    case GuardianPolicy::automatic:
      break;
  }
  // A device watchdog turns the outputs off by itself when helmcal goes silent.
  return !config.watchdog || config.watchdog->timeout.count() == 0;
}

SupplyConfig parse_supply_config(const YAML::Node& node, const std::string& file, const std::string& origin_path) {
  const yaml::Section supply(file, node, "supply");
  SupplyConfig config;
  config.source = file;
  if (supply.has("register_map")) {
    const YAML::Node ref = supply.get("register_map");
    std::string preset_path;
    const YAML::Node preset = load_preset(ref, file, origin_path, preset_path);
    (void)yaml::Section(preset_path, preset, "the register map preset");
    parse_layer(preset, config, preset_path, false);
    config.source = file + " with " + preset_path;
    config.register_map_path = preset_path;
    config.preset_dir = std::filesystem::path(preset_path).parent_path().string();
  }
  parse_layer(node, config, file, true);
  if (auto problem = find_problem(config)) throw yaml::error(file, node_of_problem(node, *problem), *problem);
  return config;
}

std::string serial_number_text(std::uint16_t high, std::uint16_t low) {
  return fmt::format("{:08d}", (static_cast<std::uint32_t>(high) << 16) | low);
}

bool IdentifyRegister::accepts(long value) const {
  return std::any_of(expect.begin(), expect.end(), [&](const IdentifyRange& r) { return value >= r.min && value <= r.max; });
}

std::string IdentifyRegister::expected_text() const {
  std::string out;
  for (const auto& r : expect) {
    out += (out.empty() ? "" : ", ") + (r.min == r.max ? std::to_string(r.min) : fmt::format("{}-{}", r.min, r.max));
  }
  return out;
}

const ModbusLinkConfig& link_config(const SupplyConfig& config, const std::string& name) {
  if (name.empty() || name == kDefaultLink) return config.link;
  return config.links.at(name);
}

ModbusLinkConfig& link_config(SupplyConfig& config, const std::string& name) {
  if (name.empty() || name == kDefaultLink) return config.link;
  return config.links.at(name);
}

std::string link_endpoint(const ModbusLinkConfig& link) {
  if (link.kind == ModbusLinkConfig::Kind::rtu) return link.rtu.device;
  return link.tcp.host + ":" + std::to_string(link.tcp.port);
}

std::vector<SupplyLink> supply_links(const SupplyConfig& config) {
  std::map<std::string, std::set<int>> units;
  auto add = [&](const RegisterRef& r, const ChannelMap& ch) { units[link_of(r, ch)].insert(unit_of(r, ch)); };
  for (const auto& ch : config.channels) {
    for (const RegisterRef* r : {&ch.setpoint.ref, &ch.readback.ref, &ch.output_enable.ref}) add(*r, ch);
    if (ch.polarity) add(ch.polarity->ref, ch);
    if (ch.status) add(ch.status->ref, ch);
    if (ch.identify) add(ch.identify->ref, ch);
  }
  if (config.watchdog) add(config.watchdog->ref, config.channels[0]);
  std::vector<SupplyLink> out;
  for (const auto& [name, ids] : units) {
    if (name != kDefaultLink && !config.links.count(name)) continue;
    const auto& link = link_config(config, name);
    out.push_back({name, link, link_endpoint(link), std::vector<int>(ids.begin(), ids.end())});
  }
  return out;
}

std::vector<std::string> presets_accepting(const std::string& dir, RegisterTable table, int address, long value) {
  std::vector<std::string> out;
  std::error_code ec;
  if (dir.empty() || !std::filesystem::is_directory(dir, ec)) return out;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& path : files) {
    try {
      const YAML::Node node = YAML::LoadFile(path.string());
      SupplyConfig preset;
      parse_layer(node, preset, path.string(), false);
      for (const auto& ch : preset.channels) {
        const auto& id = ch.identify;
        if (id && id->ref.table == table && id->ref.address == address && id->accepts(value)) {
          const std::string description = node["description"] ? node["description"].as<std::string>() : "";
          out.push_back(path.filename().string() + (description.empty() ? "" : " (" + description + ")"));
          break;
        }
      }
    } catch (const std::exception&) {
      // A file that is not a supply preset cannot fit the device: skip it.
    }
  }
  return out;
}

void validate_supply_config(const SupplyConfig& config) {
  if (auto problem = find_problem(config)) {
    throw InputError((config.source.empty() ? std::string("supply config") : config.source) + ": " + *problem);
  }
}

SupplyConfig resolve_registers(SupplyConfig c) {
  validate_supply_config(c);
  auto fill = [](RegisterRef& r, const std::string& link, int unit) {
    if (r.link.empty()) r.link = link;
    if (r.unit_id < 0) r.unit_id = unit;
  };
  for (auto& ch : c.channels) {
    if (ch.link.empty()) ch.link = kDefaultLink;
    for (RegisterRef* r : {&ch.setpoint.ref, &ch.readback.ref, &ch.output_enable.ref}) fill(*r, ch.link, ch.unit_id);
    if (ch.polarity) fill(ch.polarity->ref, ch.link, ch.unit_id);
    if (ch.status) fill(ch.status->ref, ch.link, ch.unit_id);
    if (ch.identify) fill(ch.identify->ref, ch.link, ch.unit_id);
  }
  if (c.watchdog) fill(c.watchdog->ref, c.channels[0].link, c.channels[0].unit_id);
  return c;
}

}  // namespace helmcal::hardware

#include "hardware/modbus/supply_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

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
  f.read("unit_id", ref.unit_id);
  if (auto t = f.choice("table", {"holding", "input", "coil", "discrete_input"})) ref.table = *parse_register_table(*t);
  f.read("address", ref.address);
}

void parse_scaled(const yaml::Section& f, ScaledRegister& reg) {
  f.allow_only({"unit_id", "table", "address", "type", "word_order", "scale_a_per_count", "write_multiple"});
  parse_ref(f, reg.ref);
  if (auto t = f.choice("type", {"int16", "uint16", "int32", "uint32", "float32"})) reg.type = *parse_value_type(*t);
  // high_first is ABCD (the Modbus convention), low_first CDAB.
  if (auto o = f.choice("word_order", {"high_first", "low_first"})) reg.word_order = *parse_word_order(*o);
  f.read("scale_a_per_count", reg.scale_a_per_count);
  f.read("write_multiple", reg.write_multiple);
}

void parse_switch(const yaml::Section& f, SwitchRegister& reg, const char* on_key, const char* off_key) {
  f.allow_only({"unit_id", "table", "address", on_key, off_key});
  parse_ref(f, reg.ref);
  read_u16(f, on_key, reg.on_value);
  read_u16(f, off_key, reg.off_value);
}

void parse_status(const yaml::Section& f, StatusRegister& reg) {
  f.allow_only({"unit_id", "table", "address", "faults"});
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
  f.allow_only({"unit_id", "setpoint", "readback", "output_enable", "polarity", "status"});
  f.read("unit_id", ch.unit_id);
  if (f.has("setpoint")) parse_scaled(f.child("setpoint"), ch.setpoint);
  if (f.has("readback")) parse_scaled(f.child("readback"), ch.readback);
  if (f.has("output_enable")) {
    parse_switch(f.child("output_enable"), ch.output_enable, "on", "off");
  }
  parse_optional(f, "polarity", ch.polarity,
                 [](const yaml::Section& s, SwitchRegister& r) { parse_switch(s, r, "reversed", "normal"); });
  parse_optional(f, "status", ch.status, [](const yaml::Section& s, StatusRegister& r) { parse_status(s, r); });
}

void parse_link(const yaml::Section& f, ModbusLinkConfig& link) {
  f.allow_only({"type", "host", "port", "device", "baud", "parity", "data_bits", "stop_bits", "response_timeout_ms",
                "retries", "reconnect_attempts", "reconnect_backoff_ms", "reconnect_backoff_max_ms"});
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
}

void parse_watchdog(const yaml::Section& f, SupplyWatchdog& wd) {
  f.allow_only({"unit_id", "table", "address", "timeout_ms", "ms_per_count"});
  parse_ref(f, wd.ref);
  read_ms(f, "timeout_ms", wd.timeout);
  f.read("ms_per_count", wd.ms_per_count);
}

// One layer: a preset file or the inline section (only the inline one may name a preset).
void parse_layer(const YAML::Node& node, SupplyConfig& c, const std::string& file, bool inline_section) {
  const yaml::Section f = inline_section
                              ? yaml::Section(file, node, "supply",
                                              {"name", "link", "limits", "ramp_step_ms", "settle_timeout_ms",
                                               "poll_interval_ms", "register_map", "channel_defaults", "channels",
                                               "watchdog", "guardian"})
                              : yaml::Section(file, node, "supply",
                                              {"description", "name", "link", "limits", "ramp_step_ms",
                                               "settle_timeout_ms", "poll_interval_ms", "channel_defaults",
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
  if (f.has("limits")) {
    const yaml::Section limits = f.child("limits", {"max_current_a", "max_slew_a_per_s", "readback_tolerance_a"});
    limits.read("max_current_a", c.limits.max_current_a);
    limits.read("max_slew_a_per_s", c.limits.max_slew_a_per_s);
    limits.read("readback_tolerance_a", c.limits.readback_tolerance_a);
  }
  read_ms(f, "ramp_step_ms", c.ramp_step);
  read_ms(f, "settle_timeout_ms", c.settle_timeout);
  read_ms(f, "poll_interval_ms", c.poll_interval);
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

YAML::Node load_preset(const YAML::Node& ref_node, const std::string& file, std::string& preset_path) {
  const std::string rel = yaml::as_text(file, ref_node, "supply.register_map");
  std::filesystem::path p(rel);
  if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
  preset_path = p.lexically_normal().string();
  if (!std::filesystem::is_regular_file(p)) {
    throw yaml::error(file, ref_node,
                     "register map preset '" + rel + "' not found (looked for " + preset_path +
                         "); paths are relative to this file's folder; presets ship in config/presets/");
  }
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

std::optional<std::string> check_ref(const RegisterRef& r, const ChannelMap& ch, int count, const std::string& what,
                                     std::initializer_list<RegisterTable> tables) {
  if (!r.present()) return what + " has no address: add " + what + ".address (docs/modbus.md)";
  if (r.address + count - 1 > 0xFFFF) return what + ".address must be 0..65535";
  const int unit = unit_of(r, ch);
  if (unit < 0 || unit > 255) return what + ".unit_id must be 0..255 (got " + std::to_string(unit) + ")";
  bool ok = false;
  std::string names;
  for (auto t : tables) {
    ok = ok || t == r.table;
    names += (names.empty() ? "" : " or ") + std::string(to_string(t));
  }
  if (!ok) return what + ".table must be " + names + " (got " + std::string(to_string(r.table)) + ")";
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
  const auto& k = c.link;
  if (k.kind == ModbusLinkConfig::Kind::tcp) {
    if (k.tcp.host.empty()) return std::string("supply.link.host is empty: give the supply's IP address");
    if (k.tcp.port < 1 || k.tcp.port > 65535) return std::string("supply.link.port must be 1..65535");
  } else {
    if (k.rtu.device.empty()) return std::string("supply.link.device is empty: give the serial port, e.g. /dev/ttyUSB0");
    if (k.rtu.baud <= 0) return std::string("supply.link.baud must be > 0");
    if (k.rtu.data_bits < 5 || k.rtu.data_bits > 8) return std::string("supply.link.data_bits must be 5..8");
    if (k.rtu.stop_bits < 1 || k.rtu.stop_bits > 2) return std::string("supply.link.stop_bits must be 1 or 2");
  }
  if (k.response_timeout.count() <= 0) return std::string("supply.link.response_timeout_ms must be > 0");
  if (k.retries < 0 || k.retries > 20) return std::string("supply.link.retries must be 0..20");
  if (k.reconnect_attempts < 0 || k.reconnect_attempts > 20) return std::string("supply.link.reconnect_attempts must be 0..20");
  if (k.reconnect_backoff_max < k.reconnect_backoff)
    return std::string("supply.link.reconnect_backoff_max_ms must be >= reconnect_backoff_ms");

  for (int i = 0; i < 3; ++i) {
    const auto& ch = c.channels[i];
    const std::string p = std::string("supply.channels.") + kAxisNames[i];
    if (auto e = check_ref(ch.setpoint.ref, ch, register_count(ch.setpoint.type), p + ".setpoint", {RegisterTable::holding}))
      return e;
    if (auto e = check_ref(ch.readback.ref, ch, register_count(ch.readback.type), p + ".readback",
                           {RegisterTable::holding, RegisterTable::input}))
      return e;
    if (auto e = check_ref(ch.output_enable.ref, ch, 1, p + ".output_enable", {RegisterTable::holding, RegisterTable::coil}))
      return e;
    if (ch.polarity) {
      if (auto e = check_ref(ch.polarity->ref, ch, 1, p + ".polarity", {RegisterTable::holding, RegisterTable::coil}))
        return e;
    }
    if (ch.status) {
      if (auto e = check_ref(ch.status->ref, ch, 1, p + ".status", {RegisterTable::holding, RegisterTable::input}))
        return e;
    }
    for (const ScaledRegister* r : {&ch.setpoint, &ch.readback}) {
      if (!(r->scale_a_per_count > 0) || !std::isfinite(r->scale_a_per_count))
        return p + (r == &ch.setpoint ? ".setpoint" : ".readback") + ".scale_a_per_count must be > 0";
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
    if (auto e = check_ref(w.ref, c.channels[0], 1, "supply.watchdog", {RegisterTable::holding})) return e;
    if (!(w.ms_per_count > 0)) return std::string("supply.watchdog.ms_per_count must be > 0");
    if (w.timeout.count() / w.ms_per_count > 0xFFFF) return std::string("supply.watchdog.timeout_ms does not fit the register");
  }
  return std::nullopt;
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

SupplyConfig parse_supply_config(const YAML::Node& node, const std::string& file) {
  const yaml::Section supply(file, node, "supply");
  SupplyConfig config;
  config.source = file;
  if (supply.has("register_map")) {
    const YAML::Node ref = supply.get("register_map");
    std::string preset_path;
    const YAML::Node preset = load_preset(ref, file, preset_path);
    (void)yaml::Section(preset_path, preset, "the register map preset");
    parse_layer(preset, config, preset_path, false);
    config.source = file + " with " + preset_path;
  }
  parse_layer(node, config, file, true);
  if (auto problem = find_problem(config)) throw yaml::error(file, node_of_problem(node, *problem), *problem);
  return config;
}

void validate_supply_config(const SupplyConfig& config) {
  if (auto problem = find_problem(config)) {
    throw InputError((config.source.empty() ? std::string("supply config") : config.source) + ": " + *problem);
  }
}

}  // namespace helmcal::hardware

#include "hardware/modbus/supply_config.hpp"

#include <cmath>
#include <filesystem>
#include <optional>

#include "common/yaml_error.hpp"
#include "hardware/config_yaml.hpp"
#include "hardware/modbus/register_codec.hpp"

namespace helmcal::hardware {

namespace cy = config_yaml;

namespace {

// Every layer (a preset, then the inline section) is parsed into the same struct, so a key given
// later overrides the earlier one at any depth and a key not given keeps what was there.

void read_ms(const YAML::Node& parent, const char* key, std::chrono::milliseconds& out, const std::string& file,
             const std::string& prefix) {
  int ms = static_cast<int>(out.count());
  cy::read(parent, key, ms, file, prefix);
  if (ms < 0) throw yaml_error(file, parent[key], prefix + "." + key + " must not be negative");
  out = std::chrono::milliseconds(ms);
}

void read_u16(const YAML::Node& parent, const char* key, std::uint16_t& out, const std::string& file,
              const std::string& prefix) {
  int v = out;
  cy::read(parent, key, v, file, prefix);
  if (v < 0 || v > 0xFFFF) throw yaml_error(file, parent[key], prefix + "." + key + " must be 0..65535");
  out = static_cast<std::uint16_t>(v);
}

RegisterTable read_table(const YAML::Node& parent, RegisterTable current, const std::string& file,
                         const std::string& prefix) {
  const auto node = parent["table"];
  if (!node) return current;
  const auto t = parse_register_table(cy::as_string(node, file, prefix + ".table"));
  if (!t) throw yaml_error(file, node, prefix + ".table must be holding, input, coil or discrete_input");
  return *t;
}

void parse_ref(const YAML::Node& node, RegisterRef& ref, const std::string& file, const std::string& prefix) {
  cy::read(node, "unit_id", ref.unit_id, file, prefix);
  ref.table = read_table(node, ref.table, file, prefix);
  cy::read(node, "address", ref.address, file, prefix);
}

void parse_scaled(const YAML::Node& node, ScaledRegister& reg, const std::string& file, const std::string& prefix) {
  cy::check_keys(node, {"unit_id", "table", "address", "type", "word_order", "scale_a_per_count", "write_multiple"},
                 file, prefix);
  parse_ref(node, reg.ref, file, prefix);
  if (const auto n = node["type"]) {
    const auto t = parse_value_type(cy::as_string(n, file, prefix + ".type"));
    if (!t) throw yaml_error(file, n, prefix + ".type must be int16, uint16, int32, uint32 or float32");
    reg.type = *t;
  }
  if (const auto n = node["word_order"]) {
    const auto o = parse_word_order(cy::as_string(n, file, prefix + ".word_order"));
    if (!o) throw yaml_error(file, n, prefix + ".word_order must be high_first (ABCD) or low_first (CDAB)");
    reg.word_order = *o;
  }
  cy::read(node, "scale_a_per_count", reg.scale_a_per_count, file, prefix);
  cy::read(node, "write_multiple", reg.write_multiple, file, prefix);
}

void parse_switch(const YAML::Node& node, SwitchRegister& reg, const char* on_key, const char* off_key,
                  const std::string& file, const std::string& prefix) {
  cy::check_keys(node, {"unit_id", "table", "address", on_key, off_key}, file, prefix);
  parse_ref(node, reg.ref, file, prefix);
  read_u16(node, on_key, reg.on_value, file, prefix);
  read_u16(node, off_key, reg.off_value, file, prefix);
}

void parse_status(const YAML::Node& node, StatusRegister& reg, const std::string& file, const std::string& prefix) {
  cy::check_keys(node, {"unit_id", "table", "address", "faults"}, file, prefix);
  parse_ref(node, reg.ref, file, prefix);
  if (const auto faults = node["faults"]) {
    cy::require_map(faults, file, prefix + ".faults");
    reg.faults.clear();
    for (const auto& entry : faults) {
      const int bit = cy::as_int(entry.first, file, prefix + ".faults key");
      if (bit < 0 || bit > 15) throw yaml_error(file, entry.first, prefix + ".faults: bit numbers are 0..15");
      reg.faults.push_back({bit, cy::as_string(entry.second, file, prefix + ".faults." + std::to_string(bit))});
    }
  }
}

// `polarity: null` (or `status: null`) removes what a preset defined.
template <typename T, typename Parse>
void parse_optional(const YAML::Node& parent, const char* key, std::optional<T>& out, Parse parse) {
  const auto node = parent[key];
  if (!node) return;
  if (node.IsNull()) {
    out.reset();
    return;
  }
  if (!out) out.emplace();
  parse(node, *out);
}

void parse_channel(const YAML::Node& node, ChannelMap& ch, const std::string& file, const std::string& prefix) {
  cy::check_keys(node, {"unit_id", "setpoint", "readback", "output_enable", "polarity", "status"}, file, prefix);
  cy::read(node, "unit_id", ch.unit_id, file, prefix);
  if (const auto n = node["setpoint"]) parse_scaled(n, ch.setpoint, file, prefix + ".setpoint");
  if (const auto n = node["readback"]) parse_scaled(n, ch.readback, file, prefix + ".readback");
  if (const auto n = node["output_enable"]) parse_switch(n, ch.output_enable, "on", "off", file, prefix + ".output_enable");
  parse_optional(node, "polarity", ch.polarity, [&](const YAML::Node& n, SwitchRegister& r) {
    parse_switch(n, r, "reversed", "normal", file, prefix + ".polarity");
  });
  parse_optional(node, "status", ch.status,
                 [&](const YAML::Node& n, StatusRegister& r) { parse_status(n, r, file, prefix + ".status"); });
}

void parse_link(const YAML::Node& node, ModbusLinkConfig& link, const std::string& file) {
  const std::string p = "supply.link";
  cy::check_keys(node,
                 {"type", "host", "port", "device", "baud", "parity", "data_bits", "stop_bits", "response_timeout_ms",
                  "retries", "reconnect_attempts", "reconnect_backoff_ms", "reconnect_backoff_max_ms"},
                 file, p);
  if (const auto n = node["type"]) {
    const std::string t = cy::as_string(n, file, p + ".type");
    if (t == "tcp") link.kind = ModbusLinkConfig::Kind::tcp;
    else if (t == "rtu") link.kind = ModbusLinkConfig::Kind::rtu;
    else throw yaml_error(file, n, p + ".type must be tcp or rtu (got '" + t + "')");
  }
  cy::read(node, "host", link.tcp.host, file, p);
  cy::read(node, "port", link.tcp.port, file, p);
  cy::read(node, "device", link.rtu.device, file, p);
  cy::read(node, "baud", link.rtu.baud, file, p);
  if (const auto n = node["parity"]) {
    const std::string v = cy::as_string(n, file, p + ".parity");
    if (v != "N" && v != "E" && v != "O") throw yaml_error(file, n, p + ".parity must be N, E or O");
    link.rtu.parity = v[0];
  }
  cy::read(node, "data_bits", link.rtu.data_bits, file, p);
  cy::read(node, "stop_bits", link.rtu.stop_bits, file, p);
  read_ms(node, "response_timeout_ms", link.response_timeout, file, p);
  cy::read(node, "retries", link.retries, file, p);
  cy::read(node, "reconnect_attempts", link.reconnect_attempts, file, p);
  read_ms(node, "reconnect_backoff_ms", link.reconnect_backoff, file, p);
  read_ms(node, "reconnect_backoff_max_ms", link.reconnect_backoff_max, file, p);
}

void parse_watchdog(const YAML::Node& node, SupplyWatchdog& wd, const std::string& file) {
  const std::string p = "supply.watchdog";
  cy::check_keys(node, {"unit_id", "table", "address", "timeout_ms", "ms_per_count"}, file, p);
  parse_ref(node, wd.ref, file, p);
  read_ms(node, "timeout_ms", wd.timeout, file, p);
  cy::read(node, "ms_per_count", wd.ms_per_count, file, p);
}

// One layer: a preset file or the inline section. `allow_register_map` only for the inline one.
void parse_layer(const YAML::Node& node, SupplyConfig& c, const std::string& file, bool inline_section) {
  if (inline_section) {
    cy::check_keys(node,
                   {"name", "link", "limits", "ramp_step_ms", "settle_timeout_ms", "poll_interval_ms", "register_map",
                    "channel_defaults", "channels", "watchdog"},
                   file, "supply");
  } else {
    cy::check_keys(node,
                   {"description", "name", "link", "limits", "ramp_step_ms", "settle_timeout_ms", "poll_interval_ms",
                    "channel_defaults", "channels", "watchdog"},
                   file, "the register map preset");
  }
  cy::read(node, "name", c.name, file, "supply");
  if (const auto n = node["link"]) parse_link(n, c.link, file);
  if (const auto n = node["limits"]) {
    cy::check_keys(n, {"max_current_a", "max_slew_a_per_s", "readback_tolerance_a"}, file, "supply.limits");
    cy::read(n, "max_current_a", c.limits.max_current_a, file, "supply.limits");
    cy::read(n, "max_slew_a_per_s", c.limits.max_slew_a_per_s, file, "supply.limits");
    cy::read(n, "readback_tolerance_a", c.limits.readback_tolerance_a, file, "supply.limits");
  }
  read_ms(node, "ramp_step_ms", c.ramp_step, file, "supply");
  read_ms(node, "settle_timeout_ms", c.settle_timeout, file, "supply");
  read_ms(node, "poll_interval_ms", c.poll_interval, file, "supply");
  if (const auto n = node["channel_defaults"]) {
    for (auto& ch : c.channels) parse_channel(n, ch, file, "supply.channel_defaults");
  }
  if (const auto n = node["channels"]) {
    cy::check_keys(n, {"x", "y", "z"}, file, "supply.channels");
    for (int i = 0; i < 3; ++i) {
      if (const auto cn = n[kAxisNames[i]]) {
        parse_channel(cn, c.channels[i], file, std::string("supply.channels.") + kAxisNames[i]);
      }
    }
  }
  if (const auto n = node["watchdog"]) {
    if (n.IsNull() || (n.IsScalar() && (n.Scalar() == "off" || n.Scalar() == "false"))) {
      c.watchdog.reset();
    } else {
      if (!c.watchdog) c.watchdog.emplace();
      parse_watchdog(n, *c.watchdog, file);
    }
  }
}

YAML::Node load_preset(const YAML::Node& ref_node, const std::string& file, std::string& preset_path) {
  const std::string rel = cy::as_string(ref_node, file, "supply.register_map");
  std::filesystem::path p(rel);
  if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
  preset_path = p.lexically_normal().string();
  if (!std::filesystem::is_regular_file(p)) {
    throw yaml_error(file, ref_node,
                     "register map preset '" + rel + "' not found (looked for " + preset_path +
                         "); paths are relative to this file's folder; presets ship in config/presets/");
  }
  try {
    return YAML::LoadFile(preset_path);
  } catch (const YAML::Exception& e) {
    throw InputError(preset_path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": not valid YAML: " + e.msg);
  }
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

SupplyConfig parse_supply_config(const YAML::Node& node, const std::string& file) {
  cy::require_map(node, file, "supply");
  SupplyConfig config;
  config.source = file;
  if (const auto ref = node["register_map"]) {
    std::string preset_path;
    const YAML::Node preset = load_preset(ref, file, preset_path);
    cy::require_map(preset, preset_path, "the register map preset");
    parse_layer(preset, config, preset_path, false);
    config.source = file + " with " + preset_path;
  }
  parse_layer(node, config, file, true);
  if (auto problem = find_problem(config)) throw yaml_error(file, node, *problem);
  return config;
}

void validate_supply_config(const SupplyConfig& config) {
  if (auto problem = find_problem(config)) {
    throw InputError((config.source.empty() ? std::string("supply config") : config.source) + ": " + *problem);
  }
}

}  // namespace helmcal::hardware

#include "hardware/serial/magnetometer_config.hpp"

#include <cmath>
#include <limits>
#include <regex>

#include "hardware/serial/hmc5883l_bridge.hpp"
#include "common/yaml_reader.hpp"

namespace helmcal::hardware {
namespace {

int axis_index(const std::string& name) {
  if (name == "x" || name == "X") return 0;
  if (name == "y" || name == "Y") return 1;
  if (name == "z" || name == "Z") return 2;
  return -1;
}

void read_ms(const yaml::Section& f, const char* key, std::chrono::milliseconds& out, long long min_ms) {
  if (auto ms = f.integer(key, min_ms)) out = std::chrono::milliseconds(*ms);
}

void read_positive_int(const yaml::Section& f, const char* key, int& out, int min) {
  if (auto v = f.integer(key, min, std::numeric_limits<int>::max())) out = static_cast<int>(*v);
}

yaml::Section section_fields(const YAML::Node& node, const std::string& file, const std::string& section) {
  if (!node || node.IsNull()) throw InputError(file + ": missing section '" + section + "' (see docs/serial.md)");
  return yaml::Section(file, node, section);
}

}  // namespace

double to_ut(FieldUnit unit) {
  switch (unit) {
    case FieldUnit::nT: return 0.001;
    case FieldUnit::uT: return 1.0;
    case FieldUnit::mG: return 0.1;  // 1 mG = 0.1 uT
  }
  return 1.0;
}

const char* to_string(FieldUnit unit) {
  switch (unit) {
    case FieldUnit::nT: return "nT";
    case FieldUnit::uT: return "uT";
    case FieldUnit::mG: return "mG";
  }
  return "?";
}

SerialSettings parse_serial_settings(const YAML::Node& node, const std::string& file, const std::string& section) {
  const std::string name = section + ".serial";
  if (!node || node.IsNull()) throw InputError(file + ": missing '" + name + "' (at least its path)");
  // A bare string is the path alone: `serial: /dev/ttyUSB0`.
  if (node.IsScalar()) {
    SerialSettings s;
    s.path = node.Scalar();
    if (s.path.empty()) throw yaml::error(file, node, name + " must not be empty");
    return s;
  }
  const yaml::Section f(file, node, name, {"path", "baud", "parity", "data_bits", "stop_bits", "backend"});
  SerialSettings s;
  if (!f.has("path")) f.fail("path", "is missing: the port (/dev/ttyUSB0), pseudo-terminal or tcp://host:port");
  f.read("path", s.path);
  if (s.path.empty()) f.fail("path", "must not be empty");
  f.read("baud", s.baud);
  if (s.baud <= 0) f.fail("baud", "must be positive, e.g. 115200");
  if (auto v = f.choice("parity", {"N", "E", "O"})) s.parity = (*v)[0];
  if (auto v = f.integer("data_bits", 5, 8)) s.data_bits = static_cast<int>(*v);
  if (auto v = f.integer("stop_bits", 1, 2)) s.stop_bits = static_cast<int>(*v);
  if (auto v = f.choice("backend", {"auto", "serialport", "asio", "tcp"})) s.backend = *v;
  if (s.backend == "tcp" && s.path.rfind("tcp://", 0) != 0) f.fail("path", "must be tcp://host:port for backend tcp");
  return s;
}

AxisMap parse_axis_map(const YAML::Node& section, const std::string& file) {
  AxisMap map;
  if (!section || !section.IsMap()) return map;
  if (const YAML::Node order = section["axis_order"]) {
    std::vector<std::string> names;
    if (order.IsScalar() && order.Scalar().size() == 3) {
      for (const char c : order.Scalar()) names.emplace_back(1, c);
    } else if (order.IsSequence() && order.size() == 3) {
      for (const auto& item : order) names.push_back(item.IsScalar() ? item.Scalar() : "?");
    }
    std::array<bool, 3> seen{false, false, false};
    bool ok = names.size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) {
      const int axis = axis_index(names[k]);
      ok = axis >= 0 && !seen[static_cast<std::size_t>(axis)];
      if (ok) {
        seen[static_cast<std::size_t>(axis)] = true;
        map.order[k] = axis;
      }
    }
    if (!ok) {
      throw yaml::error(file, order, "axis_order must name x, y and z once each in line order, e.g. [x, z, y] or xzy");
    }
  }
  if (const YAML::Node signs = section["axis_signs"]) {
    bool ok = signs.IsSequence() && signs.size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) {
      int s = 0;
      try {
        s = signs[k].as<int>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
      ok = ok && (s == 1 || s == -1);
      if (ok) map.sign[k] = s;
    }
    if (!ok) throw yaml::error(file, signs, "axis_signs must be three of 1 or -1, in line order, e.g. [1, -1, 1]");
  }
  return map;
}

SensorConfig parse_sensor_config(const YAML::Node& node, const std::string& file, const std::string& section,
                                 const std::vector<std::string_view>& extra_keys) {
  const yaml::Section f = section_fields(node, file, section);
  std::vector<std::string_view> keys{"serial", "gain_lsb_per_gauss", "rate_hz", "averaging", "axis_order",
                                     "axis_signs", "checksum", "open_timeout_ms", "command_timeout_ms",
                                     "max_consecutive_bad_lines", "reconnect_attempts", "reconnect_delay_ms",
                                     "self_test_samples"};
  keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
  f.allow_only(keys);
  SensorConfig c;
  c.serial = parse_serial_settings(f.get("serial"), file, section);
  f.read("gain_lsb_per_gauss", c.gain_lsb_per_gauss);
  if (hmc_gain_index(c.gain_lsb_per_gauss) < 0) {
    f.fail("gain_lsb_per_gauss", "must be one of the chip's gains: 1370 1090 820 660 440 390 330 230");
  }
  f.read("rate_hz", c.rate_hz);
  if (!(c.rate_hz > 0.0 && c.rate_hz <= 1000.0)) {
    f.fail("rate_hz", "must be one of 0.75 1.5 3 7.5 15 30 75 (the simulator also takes up to 1000)");
  }
  f.read("averaging", c.averaging);
  if (c.averaging != 1 && c.averaging != 2 && c.averaging != 4 && c.averaging != 8) {
    f.fail("averaging", "must be 1, 2, 4 or 8 (on-chip samples averaged)");
  }
  if (f.has("axis_order") || f.has("axis_signs")) {
    const AxisMap parsed = parse_axis_map(node, file);
    if (f.has("axis_order")) c.axes.order = parsed.order;
    if (f.has("axis_signs")) c.axes.sign = parsed.sign;
  }
  f.read("checksum", c.checksum);
  read_ms(f, "open_timeout_ms", c.open_timeout, 10);
  read_ms(f, "command_timeout_ms", c.command_timeout, 10);
  read_positive_int(f, "max_consecutive_bad_lines", c.max_consecutive_bad_lines, 1);
  read_positive_int(f, "reconnect_attempts", c.reconnect_attempts, 0);
  read_ms(f, "reconnect_delay_ms", c.reconnect_delay, 0);
  read_positive_int(f, "self_test_samples", c.self_test_samples, 1);
  return c;
}

ReferenceConfig parse_reference_config(const YAML::Node& node, const std::string& file, const std::string& section,
                                       const std::vector<std::string_view>& extra_keys) {
  const yaml::Section f = section_fields(node, file, section);
  std::vector<std::string_view> keys{"serial", "format", "separator", "fields", "tag", "field_count", "regex",
                                     "checksum", "unit", "axis_order", "axis_signs", "reply_prefix",
                                     "init_commands", "identify_command", "identify_reply", "query",
                                     "query_period_ms", "rate_hz", "max_field_ut", "open_timeout_ms",
                                     "max_consecutive_bad_lines", "reconnect_attempts", "reconnect_delay_ms"};
  keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
  f.allow_only(keys);
  ReferenceConfig c;
  c.serial = parse_serial_settings(f.get("serial"), file, section);
  if (auto v = f.choice("format", {"fields", "regex"})) c.format = *v;
  f.read("separator", c.separator);
  if (c.separator.empty()) f.fail("separator", "must not be empty (\" \" means any run of spaces or tabs)");
  if (f.has("fields")) {
    const YAML::Node list = f.get("fields");
    bool ok = list.IsSequence() && list.size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) {
      try {
        c.fields[k] = list[k].as<int>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
      ok = ok && c.fields[k] >= 0;
    }
    if (!ok) f.fail("fields", "must be three 0-based field numbers, the values in line order, e.g. [1, 2, 3]");
  }
  f.read("tag", c.tag);
  f.read("field_count", c.field_count);
  if (c.field_count < 0) f.fail("field_count", "must be 0 (any) or the exact number of fields");
  for (const int index : c.fields) {
    if (c.format == "fields" && c.field_count > 0 && index >= c.field_count) {
      f.fail(f.has("fields") ? "fields" : "field_count",
             "names field " + std::to_string(index) + " of lines with only " + std::to_string(c.field_count) +
                 " fields (0-based): fix " + section + ".fields or " + section + ".field_count");
    }
  }
  f.read("regex", c.regex);
  if (c.format == "regex") {
    if (c.regex.empty()) f.fail("regex", "is needed with format: regex (three capture groups)");
    try {
      const std::regex re(c.regex);
      if (re.mark_count() != 3) f.fail("regex", "must have exactly three capture groups, the values in line order");
    } catch (const std::regex_error& e) {
      f.fail("regex", std::string("is not a valid regular expression (") + e.what() + ")");
    }
  }
  f.read("checksum", c.checksum);
  if (auto unit = f.choice("unit", {"nT", "uT", "mG"})) {
    c.unit = *unit == "nT" ? FieldUnit::nT : *unit == "uT" ? FieldUnit::uT : FieldUnit::mG;
  }
  c.axes = parse_axis_map(node, file);
  f.read("reply_prefix", c.reply_prefix);
  if (auto commands = f.text_list("init_commands")) c.init_commands = *commands;
  f.read("identify_command", c.identify_command);
  f.read("identify_reply", c.identify_reply);
  f.read("query", c.query);
  read_ms(f, "query_period_ms", c.query_period, 1);
  f.read("rate_hz", c.rate_hz);
  if (!(c.rate_hz > 0.0)) f.fail("rate_hz", "must be positive");
  f.read("max_field_ut", c.max_field_ut);
  if (!(c.max_field_ut > 0.0)) f.fail("max_field_ut", "must be positive");
  read_ms(f, "open_timeout_ms", c.open_timeout, 10);
  read_positive_int(f, "max_consecutive_bad_lines", c.max_consecutive_bad_lines, 1);
  read_positive_int(f, "reconnect_attempts", c.reconnect_attempts, 0);
  read_ms(f, "reconnect_delay_ms", c.reconnect_delay, 0);
  return c;
}

}  // namespace helmcal::hardware

#pragma once
// The `sensor:` and `reference:` sections of a lab config (docs/serial.md lists every key).
// Parsed and checked before any port is opened; bad values are InputErrors at file:line:column.
#include <array>
#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "hardware/serial_line.hpp"

namespace helmcal::hardware {

// How the three values of a line map onto the sensor frame: the k-th value on the line is sensor
// axis `order[k]` (0 = x, 1 = y, 2 = z), multiplied by `sign[k]`. The HMC5883L's registers come
// X, Z, Y, so a bridge that forwards them as read has order {0, 2, 1}.
struct AxisMap {
  std::array<int, 3> order{0, 1, 2};
  std::array<int, 3> sign{1, 1, 1};
};

// YAML: `axis_order: [x, z, y]` (or "xzy") and `axis_signs: [1, -1, 1]`.
AxisMap parse_axis_map(const YAML::Node& section, const std::string& file);

struct SensorConfig {
  SerialSettings serial;
  int gain_lsb_per_gauss = 1090;             // one of 1370 1090 820 660 440 390 330 230
  double rate_hz = 75.0;                     // chip: 0.75 1.5 3 7.5 15 30 75; the simulator takes up to 1000
  int averaging = 1;                         // on-chip averaging: 1 2 4 8
  AxisMap axes{{0, 2, 1}, {1, 1, 1}};        // the bridge forwards the chip's X, Z, Y order
  bool checksum = true;                      // sample lines end in *HH (docs/protocols.md)
  std::chrono::milliseconds open_timeout{3000};     // an Arduino resets when the port opens: ~2 s
  std::chrono::milliseconds command_timeout{500};   // for each command's #OK reply
  int max_consecutive_bad_lines = 20;        // more in a row is a HardwareError
  int reconnect_attempts = 3;                // after the line fails (unplugged), before giving up
  std::chrono::milliseconds reconnect_delay{200};
  int self_test_samples = 4;                 // averaged per bias state
};

enum class FieldUnit { nT, uT, mG };
double to_ut(FieldUnit unit);  // factor: value * to_ut(unit) = uT
const char* to_string(FieldUnit unit);

struct ReferenceConfig {
  std::string role = "reference magnetometer";  // what messages call it ("sensor boom" when a sensor)
  std::string section = "reference";             // its section in the lab config ("sensors.boom"), for hints
  SerialSettings serial;
  // Line format. "fields": split at `separator` (" " means any run of spaces or tabs), the values
  // are at `fields` (0-based, in line order), `tag` if not empty must be field 0, `field_count` if
  // not 0 is the exact number of fields. "regex": `regex` must match the whole line with three
  // capture groups, the values in line order.
  std::string format = "fields";
  std::string separator = ",";
  std::array<int, 3> fields{1, 2, 3};
  std::string tag = "R";
  int field_count = 4;
  std::string regex;
  bool checksum = true;                      // lines end in *HH, XOR of the bytes before '*'
  FieldUnit unit = FieldUnit::nT;
  AxisMap axes;
  std::string reply_prefix = "#";            // lines starting with it are replies, never samples
  // Sent once after opening (e.g. "STREAM ON"); their replies are ignored.
  std::vector<std::string> init_commands;
  // Identification: sent at open, the reply is the first line starting with identify_reply
  // (empty command = the device cannot identify itself; open() then only waits for a sample).
  std::string identify_command = "ID?";
  std::string identify_reply = "#ID";
  // Polled devices: `query` is sent before each read and again every `query_period`.
  std::string query;
  std::chrono::milliseconds query_period{100};
  double rate_hz = 20.0;                     // nominal, for progress estimates
  double max_field_ut = 1000.0;              // larger magnitudes are counted as garbage
  std::chrono::milliseconds open_timeout{2000};
  int max_consecutive_bad_lines = 20;
  int reconnect_attempts = 3;
  std::chrono::milliseconds reconnect_delay{200};
};

// `node` is the section itself. Throws InputError "file:line:col: sensor.gain_lsb_per_gauss ..."
// `section` names it in messages ("sensors.boom"); `extra_keys` are keys its caller reads (a
// sensor's name, type, position).
SensorConfig parse_sensor_config(const YAML::Node& node, const std::string& file,
                                 const std::string& section = "sensor",
                                 const std::vector<std::string_view>& extra_keys = {});
ReferenceConfig parse_reference_config(const YAML::Node& node, const std::string& file,
                                       const std::string& section = "reference",
                                       const std::vector<std::string_view>& extra_keys = {});
// The `serial:` part both sections share: path, baud, parity, data_bits, stop_bits, backend.
SerialSettings parse_serial_settings(const YAML::Node& node, const std::string& file,
                                     const std::string& section);

}  // namespace helmcal::hardware

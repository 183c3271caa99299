#pragma once
// The `supply:` section of a lab config: the links to the Modbus coil supplies (one per unit if
// need be), the limits the driver enforces, and the register map of its three channels. Every key
// is documented in docs/modbus.md.
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "hardware/coil_supply.hpp"
#include "hardware/modbus/register_types.hpp"

namespace helmcal::hardware {

struct ModbusTcpLink {
  std::string host = "127.0.0.1";
  int port = 502;
};

struct ModbusRtuLink {
  std::string device;   // "/dev/ttyUSB0"
  int baud = 115200;
  char parity = 'N';    // N, E, O
  int data_bits = 8;
  int stop_bits = 1;
};

struct ModbusLinkConfig {
  enum class Kind { tcp, rtu };
  Kind kind = Kind::tcp;
  ModbusTcpLink tcp;
  ModbusRtuLink rtu;
  std::chrono::milliseconds response_timeout{200};
  int retries = 2;                                  // further attempts after a failed request
  int reconnect_attempts = 3;                       // per failure, before giving up
  std::chrono::milliseconds reconnect_backoff{50};  // first wait; doubles each attempt
  std::chrono::milliseconds reconnect_backoff_max{1000};
  // Every request on this link waits until 1/max_requests_per_s after the one before, so a slow
  // device (stock Riden firmware) is never asked faster than it answers. 0: unlimited.
  double max_requests_per_s = 0;
};

// The link that `supply.link` defines; the others are named in `supply.links`.
inline constexpr const char* kDefaultLink = "default";

// Unit ids a link can address: over RTU 1..247 (0 is the broadcast, which never answers, and
// libmodbus refuses more than 247); over TCP any byte (gateways route on it).
inline constexpr int kRtuMinUnit = 1;
inline constexpr int kRtuMaxUnit = 247;

// Where one value lives. unit_id < 0 means "the channel's unit id", and an empty link "the
// channel's link", until the map is resolved.
struct RegisterRef {
  int unit_id = -1;
  RegisterTable table = RegisterTable::holding;
  int address = -1;  // < 0: not in the map
  std::string link;  // last, so that {unit, table, address} still initialises one
  bool present() const { return address >= 0; }
};

// A number in one or two registers: setpoint or readback.
struct ScaledRegister {
  RegisterRef ref;
  ValueType type = ValueType::int16;
  WordOrder word_order = WordOrder::high_first;
  double scale_a_per_count = 1e-4;  // amperes per count
  bool write_multiple = false;      // use function 16 even for one register (some devices need it)
};

// A register or coil with two meaningful values: output enable, polarity relay.
struct SwitchRegister {
  RegisterRef ref;
  std::uint16_t on_value = 1;   // output enable: on;  polarity: reversed
  std::uint16_t off_value = 0;  // output enable: off; polarity: normal
};

struct FaultBit {
  int bit = 0;
  std::string name;  // "over-current trip"
};

struct StatusRegister {
  RegisterRef ref;                // holding or input
  std::vector<FaultBit> faults;   // any named bit set is a fault
};

// A register whose value says which device answers (the Riden's model id), read at activation
// before anything is written.
struct IdentifyRange {
  long min = 0;
  long max = 0;
};
struct IdentifyRegister {
  RegisterRef ref;                     // holding or input
  std::vector<IdentifyRange> expect;   // accepted values (a single value is min == max)
  std::string name = "identity";       // what the value means: "model id"
  // Where the register map documents them, on the same unit and table as the model id: the
  // unit's serial number (two registers, high word first, shown as 8 decimal digits) and its
  // firmware version (one register, times firmware_scale). The RD60xx: registers 1-2 and 3
  // (Baldanos/rd6006 registers.md). -1: not documented.
  int serial_number_address = -1;
  int firmware_address = -1;
  double firmware_scale = 1.0;
  // The serial number the unit of this channel must report (the lab config's identify: section,
  // as `helmcal identify` read it); empty: not checked.
  std::string expect_serial;
  bool accepts(long value) const;
  std::string expected_text() const;   // "60060-60064"
};

// "00012345": a serial number as the RD60xx's own tools show it (ShayBox/Riden riden/riden.py
// get_sn: "%08d" of high << 16 | low; Baldanos/rd6006 rd6006.py status()).
std::string serial_number_text(std::uint16_t high, std::uint16_t low);

struct ChannelMap {
  std::string link;  // empty: the default link (supply.link)
  int unit_id = 1;
  ScaledRegister setpoint;
  ScaledRegister readback;              // holding or input
  SwitchRegister output_enable;
  std::optional<SwitchRegister> polarity;  // unipolar supplies with reversing relays
  std::optional<StatusRegister> status;
  std::optional<IdentifyRegister> identify;
};

struct SupplyWatchdog {
  RegisterRef ref;                       // holding register taking the timeout
  std::chrono::milliseconds timeout{0};  // written at activate(); 0 turns it off
  double ms_per_count = 1.0;
};

// Whether helmcal starts its guardian process (src/session/guardian_client.hpp) when the outputs go
// on: `automatic` when the device has no watchdog of its own (none configured, or timeout 0).
enum class GuardianPolicy { automatic, always, never };

struct SupplyConfig {
  std::string name = "coil supply";   // for messages
  std::string source;                 // "lab.yaml" (+ " with presets/x.yaml"), for messages
  ModbusLinkConfig link;                          // the link named "default"
  std::map<std::string, ModbusLinkConfig> links;  // supply.links, by name
  std::string preset_dir;                         // the register_map preset's folder, if any
  std::string register_map_path;                  // the preset as found (absolute), if any
  SupplyLimits limits{2.0, 5.0, 0.01};
  std::chrono::milliseconds ramp_step{20};        // one setpoint write per step while ramping
  std::chrono::milliseconds settle_timeout{1000}; // readback must come within tolerance by then
  std::chrono::milliseconds poll_interval{10};    // readback polling while settling
  // How long the readback usually takes to come within tolerance after the ramp's last write (the
  // supply's own slew and the coils' L/R). Only the campaign-time prediction uses it; 0: at once.
  std::chrono::milliseconds readback_settle{0};
  // The device answers one read of several consecutive registers of a table (function 3 or 4 with
  // a count), the unmapped ones between them included: a channel's readback and status (on one
  // unit, link and table, at most kMaxBlockWords apart) are then read in one request. Only for
  // maps whose device documents every register of the span (the Riden's 11..16).
  bool block_reads = false;
  std::array<ChannelMap, 3> channels;             // x, y, z
  std::optional<SupplyWatchdog> watchdog;
  GuardianPolicy guardian = GuardianPolicy::automatic;  // supply.guardian: auto, always, never
};

// One link as the drivers, the lab lock and messages see it.
struct SupplyLink {
  std::string name;             // "default", "x", ...
  ModbusLinkConfig config;
  std::string endpoint;         // "/dev/ttyUSB0" or "192.168.10.20:502"
  std::vector<int> unit_ids;    // the units the map addresses on it, ascending
};

// The links some register of the map uses, by name. For code that must iterate them (the lab
// lock keys on each endpoint and unit). Names not defined are skipped (validation refuses them).
std::vector<SupplyLink> supply_links(const SupplyConfig& config);

// The link named `name` ("default" or empty: supply.link). Throws std::out_of_range if undefined.
const ModbusLinkConfig& link_config(const SupplyConfig& config, const std::string& name);
ModbusLinkConfig& link_config(SupplyConfig& config, const std::string& name);

// "/dev/ttyUSB0" or "host:port".
std::string link_endpoint(const ModbusLinkConfig& link);

// Presets in `dir` (file names, "riden-rd6012.yaml") whose identify register is at table/address
// and accepts `value`, each with its description; for the refusal of a device the map does not fit.
std::vector<std::string> presets_accepting(const std::string& dir, RegisterTable table, int address, long value);
// True when a guardian must watch this supply: `always`, or `auto` and no device watchdog.
bool needs_guardian(const SupplyConfig& config);

// Parses the `supply:` section. `file` is the config file's path, for messages and to resolve
// `register_map: presets/x.yaml` (the config file's folder, then the installed share folder:
// common/data_files.hpp); keys given inline
// override the preset's. Throws InputError naming file:line:column for unknown keys, wrong types,
// missing registers and limits the register types cannot hold. `origin_path`: the config `file`
// is a copy of (a run folder's lab.yaml), whose folder the preset is looked for in first.
SupplyConfig parse_supply_config(const YAML::Node& node, const std::string& file, const std::string& origin_path = "");

// The checks parse_supply_config applies, for configs built in code. Throws InputError.
void validate_supply_config(const SupplyConfig& config);

// The config validated, with every register's link and unit id explicit (a channel's own where
// the register names none; the watchdog's channel x's), so that code reading it need not know the
// defaults. Throws InputError as validate_supply_config.
SupplyConfig resolve_registers(SupplyConfig config);

}  // namespace helmcal::hardware

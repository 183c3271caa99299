#pragma once
// The `supply:` section of a lab config: the link to a Modbus coil supply, the limits the driver
// enforces, and the register map of its three channels. Every key is documented in docs/modbus.md.
#include <array>
#include <chrono>
#include <cstdint>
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
};

// Where one value lives. unit_id < 0 means "the channel's unit id" until the map is resolved.
struct RegisterRef {
  int unit_id = -1;
  RegisterTable table = RegisterTable::holding;
  int address = -1;  // < 0: not in the map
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

struct ChannelMap {
  int unit_id = 1;
  ScaledRegister setpoint;
  ScaledRegister readback;              // holding or input
  SwitchRegister output_enable;
  std::optional<SwitchRegister> polarity;  // unipolar supplies with reversing relays
  std::optional<StatusRegister> status;
};

struct SupplyWatchdog {
  RegisterRef ref;                       // holding register taking the timeout
  std::chrono::milliseconds timeout{0};  // written at activate(); 0 turns it off
  double ms_per_count = 1.0;
};

// Whether helmcal starts its guardian process (src/app/guardian_client.hpp) when the outputs go
// on: `automatic` when the device has no watchdog of its own (none configured, or timeout 0).
enum class GuardianPolicy { automatic, always, never };

struct SupplyConfig {
  std::string name = "coil supply";   // for messages
  std::string source;                 // "lab.yaml" (+ " with presets/x.yaml"), for messages
  ModbusLinkConfig link;
  SupplyLimits limits{2.0, 5.0, 0.01};
  std::chrono::milliseconds ramp_step{20};        // one setpoint write per step while ramping
  std::chrono::milliseconds settle_timeout{1000}; // readback must come within tolerance by then
  std::chrono::milliseconds poll_interval{10};    // readback polling while settling
  std::array<ChannelMap, 3> channels;             // x, y, z
  std::optional<SupplyWatchdog> watchdog;
  GuardianPolicy guardian = GuardianPolicy::automatic;  // supply.guardian: auto, always, never
};

// True when a guardian must watch this supply: `always`, or `auto` and no device watchdog.
bool needs_guardian(const SupplyConfig& config);

// Parses the `supply:` section. `file` is the config file's path, for messages and to resolve
// `register_map: presets/x.yaml` (relative to the config file's folder); keys given inline
// override the preset's. Throws InputError naming file:line:column for unknown keys, wrong types,
// missing registers and limits the register types cannot hold.
SupplyConfig parse_supply_config(const YAML::Node& node, const std::string& file);

// The checks parse_supply_config applies, for configs built in code. Throws InputError.
void validate_supply_config(const SupplyConfig& config);

}  // namespace helmcal::hardware

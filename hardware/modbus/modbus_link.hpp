#pragma once
// One libmodbus context (TCP or RTU) with the failure handling libmodbus 3.1.6 leaves to its
// user: response timeout and retries, and close + connect with bounded backoff when the link
// breaks (EPIPE, ECONNRESET, EBADF) or replies time out. Error recovery inside libmodbus stays
// MODBUS_ERROR_RECOVERY_NONE so that every failure comes back here, where the time spent is
// bounded. Not thread-safe: the owner serialises calls (a context belongs to one thread at a time).
#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hardware/driver_log.hpp"
#include "hardware/modbus/supply_config.hpp"

struct _modbus;  // libmodbus' modbus_t

namespace helmcal::hardware {

class ModbusLink {
 public:
  // `config_key` is where the link is configured ("supply.link", "supply.links.x"), for messages.
  // Each failed attempt that is retried is a warning in `log` (null: the default logger).
  ModbusLink(ModbusLinkConfig config, std::string device_name, std::string config_key = "supply.link",
             DriverLog log = nullptr);
  ~ModbusLink();
  ModbusLink(const ModbusLink&) = delete;
  ModbusLink& operator=(const ModbusLink&) = delete;

  // "Modbus TCP 127.0.0.1:1502" or "Modbus RTU /dev/ttyUSB0 115200 8N1"
  std::string describe() const;
  // Connects (with the reconnect backoff). Throws HardwareError saying what to check.
  void connect();
  void close() noexcept;
  bool connected() const { return connected_; }

  // `what` names the value for messages ("x setpoint"). All throw HardwareError naming the
  // device, unit, table and address, what went wrong and what to check.
  std::vector<std::uint16_t> read_registers(int unit, RegisterTable table, int address, int count,
                                            const std::string& what);
  bool read_bit(int unit, RegisterTable table, int address, const std::string& what);
  void write_registers(int unit, int address, std::span<const std::uint16_t> words, bool multiple,
                       const std::string& what);
  void write_coil(int unit, int address, bool on, const std::string& what);

  const ModbusLinkConfig& config() const { return config_; }
  const std::string& name() const { return device_name_; }
  std::uint64_t requests() const { return requests_; }
  std::uint64_t failures() const { return failures_; }
  std::uint64_t reconnects() const { return reconnects_; }
  std::chrono::steady_clock::time_point last_success() const { return last_success_; }

 private:
  template <typename Op>
  void run(int unit, RegisterTable table, int address, const std::string& what, Op op);
  void open_context();
  // Waits until this request fits link.max_requests_per_s (real time: the device's own pace).
  void pace();
  std::string where(int unit, RegisterTable table, int address, const std::string& what) const;

  const ModbusLinkConfig config_;
  const std::string device_name_;
  const std::string config_key_;
  const DriverLog log_;
  _modbus* ctx_ = nullptr;
  bool connected_ = false;
  std::uint64_t requests_ = 0;
  std::uint64_t failures_ = 0;
  std::uint64_t reconnects_ = 0;
  std::chrono::steady_clock::time_point last_success_{};
  std::chrono::steady_clock::time_point last_request_{};
};

}  // namespace helmcal::hardware

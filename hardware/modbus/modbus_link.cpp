#include "hardware/modbus/modbus_link.hpp"

#include <modbus/modbus.h>

#include <algorithm>
#include <cerrno>
#include <thread>

#include <fmt/format.h>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/exclusive_tty.hpp"

namespace helmcal::hardware {

namespace {

using namespace std::chrono_literals;

bool is_exception(int err) { return err > MODBUS_ENOBASE && err <= EMBXGTAR; }

// The device understood the request and refused it: retrying cannot help, the map is wrong.
bool is_refusal(int err) { return err == EMBXILFUN || err == EMBXILADD || err == EMBXILVAL; }

// The connection itself is unusable until closed and opened again (libmodbus 3.1.6 will not).
bool is_broken_link(int err) {
  return err == EPIPE || err == ECONNRESET || err == EBADF || err == ENOTCONN || err == ECONNREFUSED ||
         err == ECONNABORTED || err == EIO;
}

// A reply that did not come, or came garbled or for an earlier request: the stream may hold a
// stale reply, so it is resynchronised before the next attempt.
bool is_desync(int err) {
  return err == ETIMEDOUT || err == EMBBADDATA || err == EMBBADCRC || err == EMBBADEXC || err == EMBUNKEXC ||
         err == EMBMDATA || err == EMBBADSLAVE;
}

// 0 on success, as libmodbus returns.
int set_timeout(modbus_t* ctx, std::chrono::milliseconds t, int (*setter)(modbus_t*, uint32_t, uint32_t)) {
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(t).count();
  return setter(ctx, static_cast<uint32_t>(us / 1000000), static_cast<uint32_t>(us % 1000000));
}

}  // namespace

ModbusLink::ModbusLink(ModbusLinkConfig config, std::string device_name, std::string config_key, DriverLog log)
    : config_(std::move(config)),
      device_name_(std::move(device_name)),
      config_key_(std::move(config_key)),
      log_(driver_log_or_default(std::move(log))) {}

ModbusLink::~ModbusLink() {
  close();
  if (ctx_) modbus_free(ctx_);
}

std::string ModbusLink::describe() const {
  if (config_.kind == ModbusLinkConfig::Kind::tcp) {
    return "Modbus TCP " + config_.tcp.host + ":" + std::to_string(config_.tcp.port);
  }
  const auto& r = config_.rtu;
  return "Modbus RTU " + r.device + " " + std::to_string(r.baud) + " " + std::to_string(r.data_bits) + r.parity +
         std::to_string(r.stop_bits);
}

std::string ModbusLink::where(int unit, RegisterTable table, int address, const std::string& what) const {
  return device_name_ + " (" + describe() + ") unit " + std::to_string(unit) + " " + std::string(to_string(table)) +
         " " + std::to_string(address) + " (" + what + ")";
}

void ModbusLink::open_context() {
  if (ctx_) return;
  if (config_.kind == ModbusLinkConfig::Kind::tcp) {
    ctx_ = modbus_new_tcp_pi(config_.tcp.host.c_str(), std::to_string(config_.tcp.port).c_str());
  } else {
    const auto& r = config_.rtu;
    ctx_ = modbus_new_rtu(r.device.c_str(), r.baud, r.parity, r.data_bits, r.stop_bits);
  }
  if (!ctx_) {
    throw HardwareError(device_name_ + ": cannot create a Modbus context for " + describe() + " (" +
                        modbus_strerror(errno) + "): check " + config_key_ + " in the lab config");
  }
  // Each setting matters (a byte timeout left at libmodbus' default would stretch every failure),
  // so a refusal is an error, not a silently different link.
  const char* failed = nullptr;
  if (modbus_set_error_recovery(ctx_, MODBUS_ERROR_RECOVERY_NONE) != 0) failed = "error recovery off";
  else if (set_timeout(ctx_, config_.response_timeout, modbus_set_response_timeout) != 0) failed = "the response timeout";
  else if (set_timeout(ctx_, config_.response_timeout, modbus_set_byte_timeout) != 0) failed = "the byte timeout";
  if (failed) {
    const std::string why = modbus_strerror(errno);
    modbus_free(ctx_);
    ctx_ = nullptr;
    throw HardwareError(fmt::format("{}: libmodbus refused to set {} for {} ({}): check response_timeout_ms of this "
                                    "link in the lab config",
                                    device_name_, failed, describe(), why));
  }
}

void ModbusLink::pace() {
  if (!(config_.max_requests_per_s > 0)) return;
  const auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / config_.max_requests_per_s));
  const auto now = std::chrono::steady_clock::now();
  if (last_request_.time_since_epoch().count() != 0 && now < last_request_ + interval) {
    std::this_thread::sleep_until(last_request_ + interval);
  }
  last_request_ = std::chrono::steady_clock::now();
}

void ModbusLink::connect() {
  if (connected_) return;
  open_context();
  const int attempts = std::max(1, config_.reconnect_attempts);
  auto backoff = config_.reconnect_backoff;
  std::string last;
  for (int a = 0; a < attempts; ++a) {
    if (a > 0) {
      std::this_thread::sleep_for(backoff);
      backoff = std::min(backoff * 2, config_.reconnect_backoff_max);
    }
    if (modbus_connect(ctx_) == 0) {
      connected_ = true;
      // An RTU link's tty is ours alone while we hold it, as the instruments' lines are: a
      // second program opening it would take the replies meant for us.
      if (config_.kind == ModbusLinkConfig::Kind::rtu) claim_exclusive_tty(modbus_get_socket(ctx_));
      return;
    }
    last = modbus_strerror(errno);
  }
  const std::string check = config_.kind == ModbusLinkConfig::Kind::tcp
                                ? "check the supply is powered and on the network, and " + config_key_ + ".host/port"
                                : "check the serial adapter is plugged in and " + config_key_ + ".device";
  throw HardwareError(device_name_ + ": cannot connect to " + describe() + " after " + std::to_string(attempts) +
                      " attempt(s) (" + last + "): " + check);
}

void ModbusLink::close() noexcept {
  // TIOCEXCL belongs to the tty, not to this descriptor: cleared first, or our own reopen (the
  // next attempt, the guardian's driver) would be refused.
  if (ctx_ && connected_ && config_.kind == ModbusLinkConfig::Kind::rtu) release_exclusive_tty(modbus_get_socket(ctx_));
  if (ctx_ && connected_) modbus_close(ctx_);
  connected_ = false;
}

template <typename Op>
void ModbusLink::run(int unit, RegisterTable table, int address, const std::string& what, Op op) {
  const int attempts = 1 + std::max(0, config_.retries);
  std::string last;
  int consecutive_timeouts = 0;
  auto busy_backoff = config_.reconnect_backoff;
  for (int a = 0; a < attempts; ++a) {
    if (!connected_) {
      try {
        if (ctx_) ++reconnects_;
        connect();
      } catch (const HardwareError& e) {
        throw HardwareError(where(unit, table, address, what) + ": " + e.what());
      }
    }
    // libmodbus refuses RTU ids over 247; ignoring that would send the request to the unit set
    // last. The config check refuses such ids first; this keeps a config built in code honest.
    if (modbus_set_slave(ctx_, unit) != 0) {
      throw HardwareError(where(unit, table, address, what) + ": libmodbus refuses unit id " + std::to_string(unit) +
                          " (" + modbus_strerror(errno) + "): RTU unit ids are 1..247; fix unit_id in the lab config");
    }
    pace();
    ++requests_;
    errno = 0;
    const int rc = op(ctx_);
    if (rc >= 0) {
      last_success_ = std::chrono::steady_clock::now();
      return;
    }
    const int err = errno;
    ++failures_;
    last = modbus_strerror(err);
    if (is_refusal(err)) {
      throw HardwareError(where(unit, table, address, what) + ": the device refused the request (" + last +
                          "): check the register map (docs/modbus.md) against the device's manual");
    }
    if (a + 1 == attempts) break;
    if (is_broken_link(err)) {
      close();  // reconnected at the top of the next attempt, with backoff
    } else if (is_desync(err)) {
      if (err == ETIMEDOUT) ++consecutive_timeouts;
      // Over TCP a fresh connection is the one sure way to drop a late reply still in flight;
      // on a serial line, wait it out and flush, and reopen after repeated timeouts.
      if (config_.kind == ModbusLinkConfig::Kind::tcp || consecutive_timeouts >= 2) {
        close();
      } else {
        std::this_thread::sleep_for(std::min(config_.response_timeout, std::chrono::milliseconds(100)));
        if (modbus_flush(ctx_) < 0) close();  // the port itself failed: reopen it
      }
    } else if (is_exception(err)) {
      // Busy or failing device: give it a growing moment, so a burst of "busy" replies is ridden
      // out within the retries instead of used up in a few milliseconds.
      std::this_thread::sleep_for(busy_backoff);
      busy_backoff = std::min(busy_backoff * 2, config_.reconnect_backoff_max);
    } else {
      close();
    }
    // A retry hides the failure from the caller; the log is where a flaky link shows.
    log_->warn("{}: attempt {} of {} failed ({}); {}", where(unit, table, address, what), a + 1, attempts, last,
               connected_ ? "retrying" : "reconnecting and retrying");
  }
  throw HardwareError(where(unit, table, address, what) + ": no valid reply after " + std::to_string(attempts) +
                      " attempt(s) (last: " + last +
                      "): check the supply is powered, the link, the unit id and " + config_key_ + ".response_timeout_ms");
}

std::vector<std::uint16_t> ModbusLink::read_registers(int unit, RegisterTable table, int address, int count,
                                                      const std::string& what) {
  std::vector<std::uint16_t> out(static_cast<std::size_t>(count));
  run(unit, table, address, what, [&](modbus_t* ctx) {
    const int n = table == RegisterTable::input ? modbus_read_input_registers(ctx, address, count, out.data())
                                                : modbus_read_registers(ctx, address, count, out.data());
    if (n >= 0 && n != count) {
      errno = EMBBADDATA;
      return -1;
    }
    return n;
  });
  return out;
}

bool ModbusLink::read_bit(int unit, RegisterTable table, int address, const std::string& what) {
  std::uint8_t bit = 0;
  run(unit, table, address, what, [&](modbus_t* ctx) {
    return table == RegisterTable::discrete_input ? modbus_read_input_bits(ctx, address, 1, &bit)
                                                  : modbus_read_bits(ctx, address, 1, &bit);
  });
  return bit != 0;
}

void ModbusLink::write_registers(int unit, int address, std::span<const std::uint16_t> words, bool multiple,
                                 const std::string& what) {
  run(unit, RegisterTable::holding, address, what, [&](modbus_t* ctx) {
    if (words.size() == 1 && !multiple) return modbus_write_register(ctx, address, words[0]);
    return modbus_write_registers(ctx, address, static_cast<int>(words.size()), words.data());
  });
}

void ModbusLink::write_coil(int unit, int address, bool on, const std::string& what) {
  run(unit, RegisterTable::coil, address, what,
      [&](modbus_t* ctx) { return modbus_write_bit(ctx, address, on ? 1 : 0); });
}

}  // namespace helmcal::hardware

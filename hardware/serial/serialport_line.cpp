// SerialLine over libserialport: real ports (USB adapters, on-board UARTs).
#include <libserialport.h>

#include <algorithm>
#include <climits>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/exclusive_tty.hpp"
#include "hardware/serial/buffered_line.hpp"
#include "hardware/serial/device_path.hpp"
#include "hardware/serial/serial_backends.hpp"

namespace helmcal::hardware {
namespace {

constexpr unsigned kWriteTimeoutMs = 1000;

class SerialportLine final : public BufferedLine {
 public:
  SerialportLine(SerialSettings settings, Clock& clock) : BufferedLine(clock), settings_(std::move(settings)) {}
  ~SerialportLine() override { close(); }

  std::string describe() const override { return "serial " + settings_.path; }

  void open() override {
    close();
    // Resolved on every open: a by-id link may point at another node after a replug.
    const std::string device = resolve_device_path(settings_.path);
    if (sp_get_port_by_name(device.c_str(), &port_) != SP_OK) {
      port_ = nullptr;
      throw HardwareError("serial " + settings_.path + (device != settings_.path ? " (-> " + device + ")" : "") +
                          ": no such port (" + last_error() +
                          "): check the path with `helmcal ports` and that the adapter is plugged in");
    }
    if (sp_open(port_, SP_MODE_READ_WRITE) != SP_OK) {
      const std::string why = last_error();
      release();
      throw HardwareError("serial " + settings_.path + ": cannot open (" + why +
                          "): check no other program holds it and that you are in the dialout group");
    }
    const sp_parity parity = settings_.parity == 'E'   ? SP_PARITY_EVEN
                             : settings_.parity == 'O' ? SP_PARITY_ODD
                                                       : SP_PARITY_NONE;
    if (sp_set_baudrate(port_, settings_.baud) != SP_OK || sp_set_bits(port_, settings_.data_bits) != SP_OK ||
        sp_set_parity(port_, parity) != SP_OK || sp_set_stopbits(port_, settings_.stop_bits) != SP_OK ||
        sp_set_flowcontrol(port_, SP_FLOWCONTROL_NONE) != SP_OK) {
      const std::string why = last_error();
      close();
      throw HardwareError("serial " + settings_.path + ": cannot set " + std::to_string(settings_.baud) + " baud (" +
                          why + "): check the adapter supports it");
    }
    sp_flush(port_, SP_BUF_INPUT);
    claim_exclusive_tty(native_fd());
    assembler_.clear();
    reset_stamps();
    open_ = true;
  }

  void close() override {
    if (port_ != nullptr && open_) {
      release_exclusive_tty(native_fd());
      sp_close(port_);
    }
    open_ = false;
    release();
  }

  bool is_open() const override { return open_; }

  int native_fd() const {
    int fd = -1;
    return port_ != nullptr && sp_get_port_handle(port_, &fd) == SP_OK ? fd : -1;
  }

  void write(std::string_view data) override {
    if (!open_) throw HardwareError("serial " + settings_.path + ": write on a closed line");
    const sp_return r = sp_blocking_write(port_, data.data(), data.size(), kWriteTimeoutMs);
    if (r < 0) fail("write");
    if (static_cast<std::size_t>(r) < data.size()) {
      throw HardwareError("serial " + settings_.path + ": write timed out after " + std::to_string(kWriteTimeoutMs) +
                          " ms: check flow control and that the device is on");
    }
  }

 protected:
  std::size_t read_some(char* buffer, std::size_t size, std::chrono::milliseconds timeout) override {
    if (!open_) throw HardwareError("serial " + settings_.path + ": read on a closed line");
    const auto ms = static_cast<unsigned>(std::clamp<long long>(timeout.count(), 1, UINT_MAX));
    const sp_return r = sp_blocking_read_next(port_, buffer, size, ms);
    if (r < 0) fail("read");
    return static_cast<std::size_t>(r);
  }

  std::size_t read_ready(char* buffer, std::size_t size) override {
    if (!open_) throw HardwareError("serial " + settings_.path + ": read on a closed line");
    // A plain non-blocking read(): a tty's read waits for its flip buffers' worker before it says
    // "nothing" (n_tty_read), so 0 here means nothing is on its way.
    const sp_return r = sp_nonblocking_read(port_, buffer, size);
    if (r < 0) fail("read");
    return static_cast<std::size_t>(r);
  }

 private:
  static std::string last_error() {
    char* message = sp_last_error_message();
    std::string text = message != nullptr ? message : "unknown error";
    sp_free_error_message(message);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    return text;
  }

  void release() {
    if (port_ != nullptr) sp_free_port(port_);
    port_ = nullptr;
  }

  [[noreturn]] void fail(const char* what) {
    const std::string why = last_error();
    close();
    throw HardwareError("serial " + settings_.path + ": " + what + " failed (" + why +
                        "): the adapter was unplugged or the device reset; check the cable");
  }

  SerialSettings settings_;
  sp_port* port_ = nullptr;
  bool open_ = false;
};

}  // namespace

std::unique_ptr<SerialLine> make_serialport_line(const SerialSettings& settings, Clock& clock) {
  return std::make_unique<SerialportLine>(settings, clock);
}

}  // namespace helmcal::hardware

// SerialLine over Boost.Asio's serial_port: the backend for pseudo-terminals (/dev/pts/N), which
// libserialport 0.1.1 cannot open, and a fallback for any tty it does not know.
#include <poll.h>
#include <termios.h>

#include <algorithm>
#include <utility>  // before Asio: Boost 1.74 uses std::exchange without including it
#include <boost/asio.hpp>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/exclusive_tty.hpp"
#include "hardware/serial/asio_read.hpp"
#include "hardware/serial/asio_write.hpp"
#include "hardware/serial/buffered_line.hpp"
#include "hardware/serial/device_path.hpp"
#include "hardware/serial/serial_backends.hpp"

namespace helmcal::hardware {
namespace {

namespace asio = boost::asio;

class AsioSerialLine final : public BufferedLine {
 public:
  AsioSerialLine(SerialSettings settings, Clock& clock)
      : BufferedLine(clock), settings_(std::move(settings)), port_(io_) {}
  ~AsioSerialLine() override { close(); }

  std::string describe() const override { return "serial " + settings_.path + " (asio)"; }

  void open() override {
    close();
    boost::system::error_code ec;
    // Resolved on every open, as for libserialport: a by-id link follows the adapter.
    port_.open(resolve_device_path(settings_.path), ec);
    if (ec) {
      throw HardwareError("serial " + settings_.path + ": cannot open (" + ec.message() +
                          "): check the path, that the device is plugged in, and your access to it");
    }
    using SP = asio::serial_port_base;
    const SP::parity::type parity = settings_.parity == 'E'   ? SP::parity::even
                                    : settings_.parity == 'O' ? SP::parity::odd
                                                              : SP::parity::none;
    port_.set_option(SP::baud_rate(static_cast<unsigned>(settings_.baud)), ec);
    if (!ec) port_.set_option(SP::character_size(static_cast<unsigned>(settings_.data_bits)), ec);
    if (!ec) port_.set_option(SP::parity(parity), ec);
    if (!ec) port_.set_option(SP::stop_bits(settings_.stop_bits == 2 ? SP::stop_bits::two : SP::stop_bits::one), ec);
    if (!ec) port_.set_option(SP::flow_control(SP::flow_control::none), ec);
    if (ec) {
      close();
      throw HardwareError("serial " + settings_.path + ": cannot set " + std::to_string(settings_.baud) +
                          " baud " + std::to_string(settings_.data_bits) + settings_.parity +
                          std::to_string(settings_.stop_bits) + " (" + ec.message() + ")");
    }
    // What the device sent before we listened is stale.
    ::tcflush(port_.native_handle(), TCIFLUSH);
    claim_exclusive_tty(port_.native_handle());
    assembler_.clear();
    reset_stamps();
  }

  void close() override {
    if (port_.is_open()) {
      release_exclusive_tty(port_.native_handle());
      boost::system::error_code ignored;
      port_.close(ignored);
    }
  }

  bool is_open() const override { return port_.is_open(); }

  void write(std::string_view data) override {
    if (!port_.is_open()) throw HardwareError("serial " + settings_.path + ": write on a closed line");
    if (const boost::system::error_code ec = asio_write_all(port_, data)) fail("write", ec);
  }

 protected:
  std::size_t read_some(char* buffer, std::size_t size, std::chrono::milliseconds timeout) override {
    if (!port_.is_open()) throw HardwareError("serial " + settings_.path + ": read on a closed line");
    const AsioReadResult r = asio_read_for(io_, port_, buffer, size, timeout);
    if (r.error) fail("read", r.error);
    return r.bytes;
  }

  std::size_t read_ready(char* buffer, std::size_t size) override {
    if (!port_.is_open()) throw HardwareError("serial " + settings_.path + ": read on a closed line");
    // poll() first: FIONREAD counts only what the line discipline holds, while bytes the tty
    // received may still wait in its flip buffers for the kernel's worker; a tty's poll waits for
    // that worker before it says "nothing" (n_tty_poll), so "nothing" then means nothing.
    pollfd p{port_.native_handle(), POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0 || (p.revents & POLLIN) == 0) return 0;
    const std::size_t ready = std::min(size, asio_bytes_ready(port_.native_handle()));
    if (ready == 0) return 0;
    boost::system::error_code ec;
    const std::size_t n = port_.read_some(asio::buffer(buffer, ready), ec);
    if (ec) fail("read", ec);
    return n;
  }

 private:
  [[noreturn]] void fail(const char* what, const boost::system::error_code& ec) {
    close();
    throw HardwareError("serial " + settings_.path + ": " + what + " failed (" + ec.message() +
                        "): the device closed the line or was unplugged; check the cable and that "
                        "it is powered");
  }

  SerialSettings settings_;
  asio::io_context io_;
  asio::serial_port port_;
};

}  // namespace

std::unique_ptr<SerialLine> make_asio_serial_line(const SerialSettings& settings, Clock& clock) {
  return std::make_unique<AsioSerialLine>(settings, clock);
}

}  // namespace helmcal::hardware

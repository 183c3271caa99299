// SerialLine over raw TCP to a serial device server (ser2net, Moxa NPort in raw mode):
// "tcp://host:port". The server sets baud and framing on its side.
#include <algorithm>
#include <utility>  // before Asio: Boost 1.74 uses std::exchange without including it
#include <boost/asio.hpp>
#include <charconv>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/asio_read.hpp"
#include "hardware/serial/asio_write.hpp"
#include "hardware/serial/buffered_line.hpp"
#include "hardware/serial/serial_backends.hpp"

namespace helmcal::hardware {
namespace {

namespace asio = boost::asio;
using asio::ip::tcp;

constexpr std::chrono::milliseconds kConnectTimeout{2000};

class TcpSerialLine final : public BufferedLine {
 public:
  TcpSerialLine(SerialSettings settings, Clock& clock)
      : BufferedLine(clock), settings_(std::move(settings)), socket_(io_) {
    std::string_view rest(settings_.path);
    rest.remove_prefix(std::string_view("tcp://").size());
    const auto colon = rest.rfind(':');
    int port = 0;
    if (colon != std::string_view::npos) {
      const auto digits = rest.substr(colon + 1);
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
      if (ec != std::errc() || end != digits.data() + digits.size()) port = 0;
    }
    if (colon == std::string_view::npos || colon == 0 || port <= 0 || port > 65535) {
      throw InputError("serial path '" + settings_.path + "': expected tcp://host:port, e.g. tcp://192.168.1.20:4001");
    }
    host_ = std::string(rest.substr(0, colon));
    port_ = std::to_string(port);
  }
  ~TcpSerialLine() override { close(); }

  std::string describe() const override { return "serial server " + settings_.path; }

  void open() override {
    close();
    boost::system::error_code ec;
    tcp::resolver resolver(io_);
    const auto endpoints = resolver.resolve(host_, port_, ec);
    if (ec) {
      throw HardwareError(settings_.path + ": cannot resolve '" + host_ + "' (" + ec.message() +
                          "): check the host name of the serial server");
    }
    bool done = false;
    asio::async_connect(socket_, endpoints, [&](const boost::system::error_code& e, const tcp::endpoint&) {
      ec = e;
      done = true;
    });
    io_.restart();
    io_.run_for(kConnectTimeout);
    if (!done) {
      boost::system::error_code ignored;
      socket_.close(ignored);
      io_.restart();
      io_.run();
      throw HardwareError(settings_.path + ": no connection within " + std::to_string(kConnectTimeout.count()) +
                          " ms: check the serial server is on the network and the port number");
    }
    if (ec) {
      close();
      throw HardwareError(settings_.path + ": cannot connect (" + ec.message() +
                          "): check the serial server runs and listens on that port");
    }
    socket_.set_option(tcp::no_delay(true), ec);
    assembler_.clear();
    reset_stamps();
  }

  void close() override {
    if (socket_.is_open()) {
      boost::system::error_code ignored;
      socket_.shutdown(tcp::socket::shutdown_both, ignored);
      socket_.close(ignored);
    }
  }

  bool is_open() const override { return socket_.is_open(); }

  void write(std::string_view data) override {
    if (!socket_.is_open()) throw HardwareError(settings_.path + ": write on a closed connection");
    if (const boost::system::error_code ec = asio_write_all(socket_, data)) fail("write", ec);
  }

 protected:
  std::size_t read_some(char* buffer, std::size_t size, std::chrono::milliseconds timeout) override {
    if (!socket_.is_open()) throw HardwareError(settings_.path + ": read on a closed connection");
    const AsioReadResult r = asio_read_for(io_, socket_, buffer, size, timeout);
    if (r.error) fail("read", r.error);
    return r.bytes;
  }

  std::size_t read_ready(char* buffer, std::size_t size) override {
    if (!socket_.is_open()) throw HardwareError(settings_.path + ": read on a closed connection");
    boost::system::error_code ec;
    const std::size_t ready = std::min(size, socket_.available(ec));
    if (ec) fail("read", ec);
    if (ready == 0) return 0;
    const std::size_t n = socket_.read_some(asio::buffer(buffer, ready), ec);
    if (ec) fail("read", ec);
    return n;
  }

 private:
  [[noreturn]] void fail(const char* what, const boost::system::error_code& ec) {
    close();
    throw HardwareError(settings_.path + ": " + what + " failed (" + ec.message() +
                        "): the serial server closed the connection; check it and its device");
  }

  SerialSettings settings_;
  std::string host_;
  std::string port_;
  asio::io_context io_;
  tcp::socket socket_;
};

}  // namespace

std::unique_ptr<SerialLine> make_tcp_serial_line(const SerialSettings& settings, Clock& clock) {
  return std::make_unique<TcpSerialLine>(settings, clock);
}

}  // namespace helmcal::hardware

#pragma once
// A line-oriented serial link. Backends: libserialport for real ports, Boost.Asio for
// pseudo-terminals (libserialport 0.1.1 cannot open them), raw TCP for serial device servers.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "common/clock.hpp"

namespace helmcal::hardware {

struct SerialSettings {
  std::string path;        // "/dev/ttyUSB0", "/dev/pts/7" or "tcp://host:port"
  int baud = 115200;
  char parity = 'N';       // N, E, O
  int data_bits = 8;
  int stop_bits = 1;
  std::string backend = "auto";  // auto, serialport, asio, tcp
};

class SerialLine {
 public:
  SerialLine() = default;
  SerialLine(const SerialLine&) = delete;
  SerialLine& operator=(const SerialLine&) = delete;
  virtual ~SerialLine() = default;

  virtual std::string describe() const = 0;
  virtual void open() = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // One line without its terminator ("\n", "\r\n" or "\r"); nullopt when `timeout` passes first.
  virtual std::optional<std::string> read_line(std::chrono::milliseconds timeout) = 0;
  // The same, with the time (on the clock the line was made with) after which the line's first
  // byte arrived: the last moment the line had been found idle, nothing received and not read,
  // before it. A line that began arriving after a time T was sent after T (a device's sample:
  // measured at most one measurement and one line's transmission before it).
  struct ReceivedLine {
    std::string text;
    Clock::SteadyTime began_after;
  };
  virtual std::optional<ReceivedLine> read_received_line(std::chrono::milliseconds timeout) = 0;
  virtual void write(std::string_view data) = 0;
  // Drops whatever has been received but not read, including the rest of a line that was in
  // progress: the next line read_line() returns was begun after this call.
  virtual void discard_input() = 0;
};

// Picks the backend from settings.backend, or from the path when it is "auto". `clock` stamps the
// lines (read_received_line); the timeouts are real time.
std::unique_ptr<SerialLine> make_serial_line(const SerialSettings& settings, Clock& clock = real_clock());

}  // namespace helmcal::hardware

#pragma once
// The three SerialLine backends; make_serial_line() picks one (serial_line_factory.cpp).
#include <memory>

#include "hardware/serial_line.hpp"

namespace helmcal::hardware {

// Boost.Asio serial_port: pseudo-terminals, and any tty libserialport will not open.
std::unique_ptr<SerialLine> make_asio_serial_line(const SerialSettings& settings, Clock& clock = real_clock());
// Raw TCP to a serial device server (ser2net): path "tcp://host:port".
std::unique_ptr<SerialLine> make_tcp_serial_line(const SerialSettings& settings, Clock& clock = real_clock());
// libserialport: real ports (/dev/ttyUSB0, /dev/ttyACM0, /dev/ttyS0).
std::unique_ptr<SerialLine> make_serialport_line(const SerialSettings& settings, Clock& clock = real_clock());

// "auto" -> "tcp", "asio" or "serialport" for this path (exposed for tests).
std::string choose_backend(const SerialSettings& settings);

}  // namespace helmcal::hardware

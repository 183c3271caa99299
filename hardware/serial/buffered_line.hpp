#pragma once
// The part every SerialLine backend shares: the line assembly, the timeout loop and discarding.
// A backend supplies only the byte reads.
#include <chrono>
#include <cstddef>
#include <optional>
#include <string>

#include "hardware/serial/line_assembler.hpp"
#include "hardware/serial_line.hpp"

namespace helmcal::hardware {

class BufferedLine : public SerialLine {
 public:
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) override;
  void discard_input() override;

 protected:
  // Waits up to `timeout` for bytes; returns 0 when none came. Throws HardwareError (and closes)
  // when the line fails: the device closed it, was unplugged or the connection dropped.
  virtual std::size_t read_some(char* buffer, std::size_t size, std::chrono::milliseconds timeout) = 0;
  // What has arrived already, without waiting. Throws as read_some.
  virtual std::size_t read_ready(char* buffer, std::size_t size) = 0;
  // Drops what the operating system holds for this line but has not handed over yet (a tty keeps
  // tens of kB in flip buffers that reach the reader only later: without this a sample from
  // seconds ago can follow a flush). Returns true when it may have cut a line in two, so the
  // rest of the line arriving next must be skipped too. Default: nothing beyond read_ready.
  virtual bool drop_os_input() { return false; }

  LineAssembler assembler_;
};

}  // namespace helmcal::hardware

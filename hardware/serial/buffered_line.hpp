#pragma once
// The part every SerialLine backend shares: the line assembly, the timeout loop, discarding, and
// the stamp of each line (read_received_line). A backend supplies only the byte reads.
#include <chrono>
#include <cstddef>
#include <optional>
#include <string>

#include "common/clock.hpp"
#include "hardware/serial/line_assembler.hpp"
#include "hardware/serial_line.hpp"

namespace helmcal::hardware {

class BufferedLine : public SerialLine {
 public:
  explicit BufferedLine(Clock& clock) : clock_(clock) {}
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) override;
  std::optional<ReceivedLine> read_received_line(std::chrono::milliseconds timeout) override;
  void discard_input() override;

 protected:
  // Waits up to `timeout` for bytes; returns 0 when none came. Throws HardwareError (and closes)
  // when the line fails: the device closed it, was unplugged or the connection dropped.
  virtual std::size_t read_some(char* buffer, std::size_t size, std::chrono::milliseconds timeout) = 0;
  // What has arrived already, without waiting. Throws as read_some. 0 must mean that nothing is
  // on its way to us either, in the operating system's buffers (a tty's flip buffers included):
  // it is what the line's stamps rest on (read_received_line).
  virtual std::size_t read_ready(char* buffer, std::size_t size) = 0;
  // A new connection: nothing received yet is known to be older than now.
  void reset_stamps() { idle_at_ = clock_.now(); }

  LineAssembler assembler_;

 private:
  Clock& clock_;
  // When the line was last found idle: read_ready returned nothing. Every byte read later arrived
  // after it, so it is the stamp of those bytes.
  Clock::SteadyTime idle_at_{};
};

}  // namespace helmcal::hardware

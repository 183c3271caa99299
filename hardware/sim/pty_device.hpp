#pragma once
// A pseudo-terminal served by a simulated instrument on its own Boost.Asio thread. The instrument
// gets each command line the driver writes and a periodic tick to send samples; this class applies
// the line faults (garbage, partial, stalled, unplugged) so every instrument has them alike.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <string_view>

#include "hardware/sim/serial_faults.hpp"

namespace helmcal::sim {

// The tick period of a device that samples at rate_hz.
inline std::chrono::nanoseconds tick_period_of(double rate_hz) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(1.0 / rate_hz));
}

class PtyDevice {
 public:
  using LineHandler = std::function<void(const std::string& line)>;
  using TickHandler = std::function<void()>;
  // When each tick was due and when its handler ran: for a soak that must tell a line made late by
  // this thread's own scheduling from one the serial path held up (helmcal-flush-soak).
  using TickObserver =
      std::function<void(std::chrono::steady_clock::time_point due, std::chrono::steady_clock::time_point ran)>;

  // `link_path`, if not empty, is a symlink kept pointing at the current slave, so that a driver
  // reopening after an unplug finds the device again wherever the kernel put it.
  PtyDevice(std::string name, std::uint64_t seed, std::string link_path = {});
  ~PtyDevice();
  PtyDevice(const PtyDevice&) = delete;
  PtyDevice& operator=(const PtyDevice&) = delete;

  // Opens the pseudo-terminal and starts the thread. Handlers run on that thread.
  void start(LineHandler on_line, TickHandler on_tick, std::chrono::nanoseconds tick_period);
  void stop();
  bool running() const;
  // The link path if one was asked for, else the slave ("/dev/pts/7").
  std::string path() const;
  std::string slave_path() const;

  void set_tick_period(std::chrono::nanoseconds period);
  // Before start(): the observer runs on the device's thread at every tick, before the handler.
  void observe_ticks(TickObserver observer);
  void set_faults(const SerialFaults& faults);
  SerialFaults faults() const;

  // From a handler: sends one line with "\r\n", through the faults. Dropped when no one reads.
  void send_line(std::string_view line);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helmcal::sim

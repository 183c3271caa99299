#pragma once
// A three-axis magnetometer streaming samples: the HMC5883L behind its serial bridge, or the
// reference magnetometer at the coil centre.
#include <chrono>
#include <cstdint>
#include <string>

#include "common/clock.hpp"
#include "hardware/units.hpp"

namespace helmcal::hardware {

struct MagSample {
  std::chrono::system_clock::time_point time;  // wall time of the driver's clock when it was read, for files
  // Its line began arriving after this (steady time of the driver's clock; SerialLine::ReceivedLine):
  // the sample was measured after it, less one measurement and one line's transmission.
  Clock::SteadyTime arrived_after{};
  std::array<std::int32_t, 3> raw{0, 0, 0};  // counts as the device sent them (sensor axis order)
  Vec3 field_ut = Vec3::Zero();              // sensor frame, uT
  bool overflow = false;                     // any axis at the device's overflow mark
  bool invalid = false;                      // not usable (e.g. non-finite after conversion)
};

// Counters of what a line-based driver skipped, for the report and for fault tests.
struct StreamStats {
  std::uint64_t samples = 0;
  std::uint64_t garbage_lines = 0;    // unparseable, partial or non-numeric
  std::uint64_t timeouts = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t held_up_waits = 0;    // waits this process slept through and started again (deadline.hpp)
};

struct SelfTestResult {
  bool passed = false;
  Vec3 positive_bias_counts = Vec3::Zero();
  Vec3 negative_bias_counts = Vec3::Zero();
  std::string detail;  // the limits used and which axis failed
};

class Magnetometer {
 public:
  Magnetometer() = default;
  Magnetometer(const Magnetometer&) = delete;
  Magnetometer& operator=(const Magnetometer&) = delete;
  virtual ~Magnetometer() = default;

  virtual std::string describe() const = 0;
  // Opens the line and configures the device; returns its identification.
  virtual std::string open() = 0;
  virtual void close() = 0;
  // Discards buffered samples so the next read() is taken after this call (after a settle).
  virtual void flush() = 0;
  // The next sample. Garbage lines are counted and skipped; throws HardwareError when the stream
  // stalls for `timeout` or too many bad lines come in a row.
  virtual MagSample read(std::chrono::milliseconds timeout) = 0;
  // The first sample whose line began arriving at or after `t` (on the driver's clock: the one the
  // engine waits on), the ones before it skipped: the first measured after a settle that ended at
  // `t`, with nothing discarded that came later. Throws as read() when none comes within `timeout`.
  // The default reads until arrived_after says so.
  virtual MagSample read_after(Clock::SteadyTime t, std::chrono::milliseconds timeout);
  virtual StreamStats stats() const = 0;
  // Nominal output rate, for progress estimates.
  virtual double rate_hz() const = 0;

  virtual bool supports_self_test() const { return false; }
  virtual SelfTestResult self_test() { return {false, Vec3::Zero(), Vec3::Zero(), "not supported"}; }
};

}  // namespace helmcal::hardware

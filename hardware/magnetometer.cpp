#include "hardware/magnetometer.hpp"

#include "hardware/hardware_error.hpp"

namespace helmcal::hardware {

MagSample Magnetometer::read_after(Clock::SteadyTime t, std::chrono::milliseconds timeout) {
  using Real = std::chrono::steady_clock;
  const auto deadline = Real::now() + timeout;
  while (true) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Real::now());
    if (left.count() <= 0) {
      throw HardwareError(describe() + ": no sample measured after the settle within " +
                          std::to_string(timeout.count()) + " ms (stream stalled)");
    }
    MagSample s = read(left);
    if (s.arrived_after >= t) return s;
  }
}

}  // namespace helmcal::hardware

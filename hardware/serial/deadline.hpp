#pragma once

#include <chrono>

namespace helmcal::hardware {

// What is left of a steady-clock deadline, rounded up: a read given it never ends before the
// deadline (zero or less once it has passed).
inline std::chrono::milliseconds remaining_until(std::chrono::steady_clock::time_point deadline) {
  return std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
}

}  // namespace helmcal::hardware

#pragma once
// Where a point fell against the simulated lab's recurring ambient step (simulation.ambient.steps,
// hardware/sim/ambient_disturbance.hpp), for the ambient tests that judge points inside and
// outside it by the simulator's clock.
#include <algorithm>
#include <cmath>

#include "hardware/sim/ambient_disturbance.hpp"

namespace helmcal::test {

// Seconds from `t_s` (the world's time) to the nearest edge of `step`, on or off. A point this
// close to an edge may have been measured on either side of it.
inline double seconds_from_step_edge(const sim::AmbientStep& step, double t_s) {
  const double phase = std::fmod(t_s - step.at_s + 100 * step.every_s, step.every_s);
  return std::min({phase, std::abs(phase - step.for_s), step.every_s - phase});
}

}  // namespace helmcal::test

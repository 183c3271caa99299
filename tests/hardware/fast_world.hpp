#pragma once
// The simulated world with coils that follow their current within a millisecond, for the
// supply tests that step a ManualClock and check exact moments.
#include "hardware/sim/world.hpp"

namespace helmcal::sim {

inline WorldConfig fast_world() {
  WorldConfig w;
  w.coil_time_constant_s = 0.001;
  return w;
}

}  // namespace helmcal::sim

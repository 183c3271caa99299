#include "sequencer/ambient_filter.hpp"

#include <algorithm>
#include <cmath>

namespace helmcal::sequencer {

void AmbientFilter::add(const Vec3& change_ut, double time_s) {
  if (empty_ || time_constant_s_ <= 0.0) {
    value_ut_ = change_ut;
  } else {
    // A sample out of order (two instruments' clocks) counts as simultaneous, never as negative time.
    const double dt_s = std::max(0.0, time_s - last_time_s_);
    value_ut_ += (1.0 - std::exp(-dt_s / time_constant_s_)) * (change_ut - value_ut_);
  }
  last_time_s_ = empty_ ? time_s : std::max(last_time_s_, time_s);
  empty_ = false;
}

}  // namespace helmcal::sequencer

#include "live/hil_ambient.hpp"

#include "sequencer/ambient_change.hpp"

namespace helmcal::live {

HilAmbient::HilAmbient(const sequencer::MonitorBaseline& baseline, double filter_s, Clock::Duration settle)
    : baseline_(baseline), filter_(filter_s), settle_(settle) {}

void HilAmbient::coils_commanded(Clock::SteadyTime done, const hardware::Vec3& current_a) {
  current_a_ = current_a;
  settled_from_ = done + settle_;
}

bool HilAmbient::add(const hardware::MagSample& s) {
  if (s.arrived_after < settled_from_ || s.invalid || s.overflow || !s.field_ut.allFinite()) {
    ++passed_over_;
    return false;
  }
  filter_.add(sequencer::ambient_change_ut(baseline_, s.field_ut, current_a_), sequencer::filter_time_s(s));
  last_used_ = s.arrived_after;
  ++used_;
  return true;
}

}  // namespace helmcal::live

#pragma once
// The ambient change d for `helmcal hil` (docs/hil.md, docs/ambient.md): each monitor sample taken
// with the coils at known currents becomes d = m - K_m I - E_m (sequencer/ambient_change.hpp) and
// goes through the campaign's low-pass (sequencer/ambient_filter.hpp), whose value `ambient:
// cancel` takes out of the next set. A client's sets come at its own pace, not after a settle as
// a sweep's points do, so a sample whose line began less than `settle` after the coils were last
// commanded is passed over: the coils (their L/R) and the monitor's own reading were still moving
// then, and the currents it saw are those of no set.
#include "common/clock.hpp"
#include "hardware/magnetometer.hpp"
#include "sequencer/ambient_filter.hpp"
#include "sequencer/step_context.hpp"

namespace helmcal::live {

class HilAmbient {
 public:
  HilAmbient(const sequencer::MonitorBaseline& baseline, double filter_s, Clock::Duration settle);

  // The coils were commanded to `current_a` (a set, or zero), the supply's call returning at
  // `done`. Every sample that came before the call must have been given (add) first: those are
  // taken with the currents before it.
  void coils_commanded(Clock::SteadyTime done, const hardware::Vec3& current_a);
  // One monitor sample; false when it was passed over (taken while the coils moved, or unusable).
  bool add(const hardware::MagSample& s);

  bool empty() const { return filter_.empty(); }
  // The filtered d (zero before the first sample used), and the time of the last sample used.
  hardware::Vec3 value_ut() const { return filter_.value_ut(); }
  Clock::SteadyTime last_used() const { return last_used_; }
  long used() const { return used_; }
  long passed_over() const { return passed_over_; }

 private:
  sequencer::MonitorBaseline baseline_;
  sequencer::AmbientFilter filter_;
  Clock::Duration settle_;
  hardware::Vec3 current_a_ = hardware::Vec3::Zero();
  Clock::SteadyTime settled_from_{};  // samples whose line began before this are passed over
  Clock::SteadyTime last_used_{};
  long used_ = 0;
  long passed_over_ = 0;
};

}  // namespace helmcal::live

#pragma once
// The filter between the monitor's ambient change d and the set-points of `ambient: cancel`
// (docs/ambient.md): a first-order low-pass over the monitor's samples, in time, so that a gap
// between samples (a point's ramp and settle) weighs the older value down as the time it spans,
// not as one sample.
#include "hardware/units.hpp"

namespace helmcal::sequencer {

using hardware::Vec3;

class AmbientFilter {
 public:
  AmbientFilter() = default;
  explicit AmbientFilter(double time_constant_s) : time_constant_s_(time_constant_s) {}

  // A sample of d taken at `time_s` (any fixed origin, increasing). The first one is the value;
  // each one after moves it by 1 - exp(-dt / tau) of the way. A time constant of 0 keeps the
  // latest sample.
  void add(const Vec3& change_ut, double time_s);

  bool empty() const { return empty_; }
  // The filtered d; zero before the first sample.
  Vec3 value_ut() const { return value_ut_; }
  double time_constant_s() const { return time_constant_s_; }

 private:
  double time_constant_s_ = 0.0;
  bool empty_ = true;
  Vec3 value_ut_ = Vec3::Zero();
  double last_time_s_ = 0.0;
};

}  // namespace helmcal::sequencer

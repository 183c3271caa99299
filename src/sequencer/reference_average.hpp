#pragma once
// The reference magnetometer's mean and its standard error over a few samples after a settle:
// how earth_field and playback read the field the coils make.
#include "sequencer/step_context.hpp"

namespace helmcal::sequencer {

struct ReferenceAverage {
  Vec3 mean_ut = Vec3::Zero();
  Vec3 sem_ut = Vec3::Zero();
  int used = 0;
};

// Waits `settle`, then averages `samples` usable samples from the first whose line began after
// the settle. Throws HardwareError when too many samples are unusable.
ReferenceAverage read_reference(StepContext& ctx, int samples, Millis settle);

// The same with the monitor (the lab has one) in the same settled window, on its own thread: its
// `monitor_samples` take about as long as the reference's.
struct ReferenceAndMonitor {
  ReferenceAverage reference;
  ReferenceAverage monitor;
};
ReferenceAndMonitor read_reference_and_monitor(StepContext& ctx, int samples, int monitor_samples, Millis settle);

// `samples` usable samples of `device` from the first whose line began after `settled`; no
// observer, no engine: safe on another thread. Throws HardwareError as read_reference.
ReferenceAverage average_after(hardware::Magnetometer& device, Clock::SteadyTime settled, int samples);

}  // namespace helmcal::sequencer

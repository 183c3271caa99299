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

}  // namespace helmcal::sequencer

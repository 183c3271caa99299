#include "sequencer/reference_average.hpp"

#include "hardware/hardware_error.hpp"

namespace helmcal::sequencer {

ReferenceAverage read_reference(StepContext& ctx, int samples, Millis settle) {
  hardware::Magnetometer& reference = *ctx.lab.reference;
  ctx.control.sleep(settle);
  // Samples from the first whose line began after the settle (the earlier ones are passed over).
  const auto settled = ctx.clock.now();
  ReferenceAverage out;
  Vec3 sum = Vec3::Zero(), sum_sq = Vec3::Zero();
  int attempts = 0;
  bool first = true;
  while (out.used < samples) {
    const hardware::MagSample s = first ? reference.read_after(settled, Millis(3000)) : reference.read(Millis(3000));
    first = false;
    if (s.invalid || s.overflow || !s.field_ut.allFinite()) {
      if (++attempts > 3 * samples + 10) {
        throw hardware::HardwareError(reference.describe() + ": too many unusable samples: check the reference "
                                      "magnetometer's range and cable");
      }
      continue;
    }
    sum += s.field_ut;
    sum_sq += s.field_ut.cwiseProduct(s.field_ut);
    ++out.used;
  }
  const double n = out.used;
  out.mean_ut = sum / n;
  ctx.control.notify([&](RunObserver& o) { o.on_reading({"reference", out.mean_ut, reference.rate_hz()}); });
  if (out.used > 1) {
    const Vec3 var = ((sum_sq - n * out.mean_ut.cwiseProduct(out.mean_ut)) / (n - 1)).cwiseMax(0.0);
    out.sem_ut = (var / n).cwiseSqrt();
  }
  return out;
}

}  // namespace helmcal::sequencer

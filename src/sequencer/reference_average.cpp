#include "sequencer/reference_average.hpp"

#include <future>

#include "hardware/hardware_error.hpp"

namespace helmcal::sequencer {

ReferenceAverage average_after(hardware::Magnetometer& device, Clock::SteadyTime settled, int samples) {
  ReferenceAverage out;
  Vec3 sum = Vec3::Zero(), sum_sq = Vec3::Zero();
  int attempts = 0;
  bool first = true;
  while (out.used < samples) {
    const hardware::MagSample s = first ? device.read_after(settled, Millis(3000)) : device.read(Millis(3000));
    first = false;
    if (s.invalid || s.overflow || !s.field_ut.allFinite()) {
      if (++attempts > 3 * samples + 10) {
        throw hardware::HardwareError(device.describe() + ": too many unusable samples: check the magnetometer's "
                                      "range and cable");
      }
      continue;
    }
    sum += s.field_ut;
    sum_sq += s.field_ut.cwiseProduct(s.field_ut);
    ++out.used;
  }
  const double n = out.used;
  out.mean_ut = sum / n;
  if (out.used > 1) {
    const Vec3 var = ((sum_sq - n * out.mean_ut.cwiseProduct(out.mean_ut)) / (n - 1)).cwiseMax(0.0);
    out.sem_ut = (var / n).cwiseSqrt();
  }
  return out;
}

ReferenceAverage read_reference(StepContext& ctx, int samples, Millis settle) {
  hardware::Magnetometer& reference = *ctx.lab.reference;
  ctx.control.sleep(settle);
  // Samples from the first whose line began after the settle (the earlier ones are passed over).
  const ReferenceAverage out = average_after(reference, ctx.clock.now(), samples);
  ctx.control.notify([&](RunObserver& o) { o.on_reading({"reference", out.mean_ut, reference.rate_hz()}); });
  return out;
}

ReferenceAndMonitor read_reference_and_monitor(StepContext& ctx, int samples, int monitor_samples, Millis settle) {
  hardware::Magnetometer& reference = *ctx.lab.reference;
  ctx.control.sleep(settle);
  const auto settled = ctx.clock.now();
  auto monitor = std::async(std::launch::async, average_after, std::ref(*ctx.lab.monitor), settled, monitor_samples);
  ReferenceAndMonitor out;
  try {
    out.reference = average_after(reference, settled, samples);
  } catch (...) {
    monitor.wait();  // the monitor's thread must not outlive its device's reader
    throw;
  }
  out.monitor = monitor.get();
  ctx.control.notify([&](RunObserver& o) { o.on_reading({"reference", out.reference.mean_ut, reference.rate_hz()}); });
  return out;
}

}  // namespace helmcal::sequencer

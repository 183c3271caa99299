#pragma once
// The ambient change a monitor sees, d(t) = m(t) - K_m I(t) - E_m (docs/ambient.md): its reading
// less what the coils make at its place and its baseline from the earth_field reversals. Sampled
// beside every point, on its own thread, over the same window as the sensors.
#include <atomic>
#include <future>
#include <vector>

#include "hardware/magnetometer.hpp"
#include "sequencer/ambient_filter.hpp"
#include "sequencer/step_context.hpp"

namespace helmcal::sequencer {

// d for one monitor reading with the coils at `current_a` (uT, coil frame).
Vec3 ambient_change_ut(const MonitorBaseline& baseline, const Vec3& monitor_ut, const Vec3& current_a);

// What the monitor saw over one point.
struct AmbientPoint {
  Vec3 change_ut = Vec3::Zero();  // mean d over the point's monitor samples
  double spread_ut = 0.0;         // the largest |d_i - d_j| within the point: how far d moved in it
  int samples = 0;
  AmbientFilter filter;           // the filter given, with every sample of the point added
};

// A sample's time for the filter: seconds of its wall time.
double filter_time_s(const hardware::MagSample& s);

// The monitor read from the first sample whose line began after `settled` until finish() is
// called, and one sample more, so the window covers the sensors' whole sampling. Each sample also
// goes through `filter` (a copy; finish() returns it).
class MonitorSampler {
 public:
  MonitorSampler(hardware::Magnetometer& monitor, const MonitorBaseline& baseline, const Vec3& current_a,
                 Clock::SteadyTime settled, Millis timeout, AmbientFilter filter = {});
  ~MonitorSampler();  // waits for the thread
  MonitorSampler(const MonitorSampler&) = delete;
  MonitorSampler& operator=(const MonitorSampler&) = delete;

  // Stops after the next sample; throws the monitor's HardwareError.
  AmbientPoint finish();

 private:
  std::atomic<bool> stop_{false};
  std::future<AmbientPoint> result_;
};

}  // namespace helmcal::sequencer

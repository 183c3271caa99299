#include "sequencer/ambient_change.hpp"

#include <algorithm>

#include "hardware/hardware_error.hpp"

namespace helmcal::sequencer {

Vec3 ambient_change_ut(const MonitorBaseline& baseline, const Vec3& monitor_ut, const Vec3& current_a) {
  return monitor_ut - baseline.coil_matrix_ut_per_a * current_a - baseline.earth_field_ut;
}

double filter_time_s(const hardware::MagSample& s) {
  return std::chrono::duration<double>(s.time.time_since_epoch()).count();
}

namespace {

AmbientPoint sample_monitor(hardware::Magnetometer& monitor, MonitorBaseline baseline, Vec3 current_a,
                            Clock::SteadyTime settled, Millis timeout, AmbientFilter filter,
                            const std::atomic<bool>& stop) {
  std::vector<Vec3> changes;
  int unusable = 0;
  bool first = true;
  // One sample at least, and one after the sensors finished.
  for (bool last = false; !last;) {
    last = stop.load();
    const hardware::MagSample s = first ? monitor.read_after(settled, timeout) : monitor.read(timeout);
    first = false;
    if (s.invalid || s.overflow || !s.field_ut.allFinite()) {
      if (++unusable > 20) {
        throw hardware::HardwareError(monitor.describe() + ": too many unusable samples: check the monitor "
                                      "magnetometer's range and cable");
      }
      last = false;
      continue;
    }
    changes.push_back(ambient_change_ut(baseline, s.field_ut, current_a));
    filter.add(changes.back(), filter_time_s(s));
  }
  AmbientPoint out;
  out.filter = filter;
  out.samples = static_cast<int>(changes.size());
  for (const Vec3& d : changes) out.change_ut += d / out.samples;
  for (std::size_t i = 0; i < changes.size(); ++i) {
    for (std::size_t j = i + 1; j < changes.size(); ++j) {
      out.spread_ut = std::max(out.spread_ut, (changes[i] - changes[j]).norm());
    }
  }
  return out;
}

}  // namespace

MonitorSampler::MonitorSampler(hardware::Magnetometer& monitor, const MonitorBaseline& baseline, const Vec3& current_a,
                               Clock::SteadyTime settled, Millis timeout, AmbientFilter filter)
    : result_(std::async(std::launch::async, sample_monitor, std::ref(monitor), baseline, current_a, settled, timeout,
                         filter, std::cref(stop_))) {}

MonitorSampler::~MonitorSampler() {
  stop_ = true;
  if (result_.valid()) result_.wait();
}

AmbientPoint MonitorSampler::finish() {
  stop_ = true;
  return result_.get();
}

}  // namespace helmcal::sequencer

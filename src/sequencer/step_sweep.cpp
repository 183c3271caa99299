// sweep: n field vectors over the sphere in one fixture orientation. For target b (sensor frame)
// the coils command R b, so the currents are I = K^-1 (R b - E_hat): the orientation's flips.
// Each point's samples are on disk (in its journal record, fsync'd) before the next point starts.
// Every sensor of the campaign is sampled at each point, in the same settled window.
#include <algorithm>
#include <exception>
#include <filesystem>
#include <future>
#include <set>

#include "calibration/earth_field.hpp"
#include "calibration/sphere_points.hpp"
#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/ambient_change.hpp"
#include "sequencer/progress.hpp"
#include "sequencer/step_runners.hpp"
#include "sequencer/sweep_order.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {

namespace {

// One sensor's share of a point: its rows for measurements.csv and its averaged readings.
struct SensorPoint {
  std::vector<runfolder::MeasurementRow> rows;
  calibration::PointSamples point;
  double rate_hz = 0.0;  // measured over the point's samples (0 when fewer than two)
  std::exception_ptr error;
};

// The point's samples of one sensor. The first is the first whose line began after the settle
// ended (what came before is passed over, not flushed): on average half a period away, not the
// one and a half a flush cost (it cut the line on its way, then the next was waited for). The
// rest follow it.
SensorPoint sample_sensor(const SensorUnderTest& sensor, const SweepStep& s, Clock::SteadyTime settled,
                          const runfolder::MeasurementRow& common) {
  SensorPoint out;
  out.point = {common.point, common.target_sensor_ut, {}};
  try {
    std::chrono::system_clock::time_point first_time{}, last_time{};
    for (int k = 0; k < s.samples; ++k) {
      const hardware::MagSample m =
          k == 0 ? sensor.device->read_after(settled, s.sample_timeout) : sensor.device->read(s.sample_timeout);
      if (k == 0) first_time = m.time;
      last_time = m.time;
      runfolder::MeasurementRow row = common;
      row.sample = k;
      row.raw = m.raw;
      row.field_ut = m.field_ut;
      row.overflow = m.overflow;
      row.invalid = m.invalid || !m.field_ut.allFinite();
      row.time = iso_utc(m.time);
      row.sensor = sensor.name;
      if (!row.overflow && !row.invalid) out.point.readings_ut.push_back(m.field_ut);
      out.rows.push_back(row);
    }
    const double span_s = std::chrono::duration<double>(last_time - first_time).count();
    out.rate_hz = s.samples > 1 && span_s > 0 ? (s.samples - 1) / span_s : 0.0;
  } catch (...) {
    out.error = std::current_exception();
  }
  return out;
}

// Every sensor in the same settled window: the primary on this thread, each other on its own,
// so a point takes the slowest sensor's time, not the sum.
std::vector<SensorPoint> sample_sensors(const std::vector<SensorUnderTest>& sensors, const SweepStep& s,
                                        Clock::SteadyTime settled, const runfolder::MeasurementRow& common) {
  std::vector<std::future<SensorPoint>> others;
  for (std::size_t i = 1; i < sensors.size(); ++i) {
    others.push_back(std::async(std::launch::async, sample_sensor, std::cref(sensors[i]), std::cref(s), settled,
                                std::cref(common)));
  }
  std::vector<SensorPoint> out;
  out.push_back(sample_sensor(sensors.front(), s, settled, common));
  for (auto& f : others) out.push_back(f.get());
  return out;
}

std::string what_of(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown error";
  }
}

PointEvent point_event(const Progress& progress, int index, const std::string& sweep, const Vec3& target_sensor,
                       const std::vector<SensorUnderTest>& sensors, const std::vector<SensorPoint>& points,
                       const Vec3& set_a, const Vec3& readback_a) {
  PointEvent e;
  e.step = index;
  e.sweep = sweep;
  e.point = points.front().point.point;
  e.sweep_done = progress.sweep_done();
  e.sweep_total = progress.sweep_total();
  e.points_done = progress.campaign_done();
  e.points_total = progress.campaign_total();
  e.sweep_eta_s = static_cast<double>(progress.sweep_eta().count());
  e.campaign_eta_s = static_cast<double>(progress.campaign_eta().count());
  e.target_sensor_ut = target_sensor;
  for (std::size_t i = 0; i < points.size(); ++i) {
    e.sensors.push_back({sensors[i].name, calibration::mean_reading_ut(points[i].point), points[i].rate_hz});
  }
  e.measured_ut = e.sensors.front().measured_ut;
  e.sensor_rate_hz = e.sensors.front().rate_hz;
  e.set_a = set_a;
  e.readback_a = readback_a;
  return e;
}

}  // namespace

SweepOutcome run_sweep(int index, const SweepStep& s, SweepInputs in, StepContext& ctx) {
  const EngineLab& lab = ctx.lab;
  Progress& progress = ctx.progress;
  const std::string name(hardware::to_string(s.orientation));
  const Mat3 r = hardware::rotation(s.orientation);
  const std::vector<Vec3> directions = s.distribution == PointDistribution::equal_area
                                           ? calibration::equal_area_points(s.points)
                                           : calibration::uniform_random_points(s.points, s.seed);
  const std::set<long>& done = in.done;
  std::vector<SensorUnderTest> sensors = in.sensors.empty() ? lab.all_sensors() : in.sensors;
  SweepOutcome out;
  out.sweeps = std::move(in.sweeps);
  for (const SensorUnderTest& sensor : sensors) {
    calibration::OrientationSweep& sweep = out.sweeps[sensor.name];
    sweep.orientation = name;
    sweep.rotation = r;
  }
  progress.begin_sweep(name, s.points, static_cast<long>(done.size()));
  ctx.log.info("sweep {}: {} points of {} uT, {} samples each, settle {} ms{}{}", name, s.points, s.field_ut,
               s.samples, s.settle.count(),
               sensors.size() > 1 ? ", " + std::to_string(sensors.size()) + " sensors" : "",
               done.empty() ? "" : ", resuming after " + std::to_string(done.size()) + " done");

  const double max_a = lab.supply->limits().max_current_a;
  const std::vector<long> order =
      sweep_visit_order(s, directions, in.coils.matrix_used_ut_per_a, in.coils.earth_field_ut,
                        in.figures ? relayed_channels(in.figures->supply) : std::array<bool, 3>{});
  Clock& clock = ctx.clock;
  SweepTiming timing;
  AmbientFilter filter(in.ambient.filter_s);
  for (const long p : order) {
    if (done.count(p)) continue;
    const auto point_start = clock.now();
    ctx.control.safe_point("in sweep " + name + " before point " + std::to_string(p));
    const Vec3 target_sensor = s.field_ut * directions[static_cast<std::size_t>(p)];
    const Vec3 target_coil = r * target_sensor;
    // ambient: cancel takes the latest filtered d out of the set-point. A point it did not cancel
    // well (no d yet at a sweep's first point, a step's edge between the d and the sampling, d
    // moving within it) is measured again once, with the d just measured; what is left then is
    // flagged as watch flags it. Under watch with `remeasure`, a flagged point is measured again
    // up to that many times.
    const bool cancel = in.ambient.mode == AmbientPolicy::Mode::cancel && lab.monitor && in.coils.monitor;
    const bool watch = in.ambient.mode == AmbientPolicy::Mode::watch && lab.monitor && in.coils.monitor;
    Vec3 current, cancelled_ut = Vec3::Zero();
    Clock::SteadyTime ramp_start{}, settle_start{}, sampling_start{};
    runfolder::MeasurementRow common;
    std::vector<SensorPoint> points;
    std::optional<AmbientPoint> ambient;
    for (int attempt = 0;; ++attempt) {
      const bool had_d = !filter.empty();
      cancelled_ut = cancel ? filter.value_ut() : Vec3::Zero();
      current = calibration::compensation_currents_a(in.coils.matrix_used_ut_per_a,
                                                     in.coils.earth_field_ut + cancelled_ut, target_coil);
      if (current.cwiseAbs().maxCoeff() > max_a) {
        throw JobError("sweep " + name + " point " + std::to_string(p) + " needs more than the supply's " +
                       std::to_string(max_a) + " A: the measured Earth field is larger than the config's "
                       "coils.earth_field_max_ut allows; lower field_ut or check the estimate");
      }
      ctx.control.outputs_on();
      ramp_start = clock.now();
      lab.supply->set_currents(current);
      settle_start = clock.now();
      ctx.control.sleep(s.settle);
      sampling_start = clock.now();

      common.orientation = name;
      common.point = p;
      common.target_coil_ut = target_coil;
      common.target_sensor_ut = target_sensor;
      common.set_a = current;
      // The monitor beside the sensors, over the same window: the ambient change during the point.
      std::optional<MonitorSampler> monitor;
      if (lab.monitor && in.coils.monitor) {
        monitor.emplace(*lab.monitor, *in.coils.monitor, current, sampling_start, s.sample_timeout, filter);
      }
      points = sample_sensors(sensors, s, sampling_start, common);
      ambient.reset();
      if (monitor) {
        ambient = monitor->finish();
        filter = ambient->filter;
      }
      const bool flagged = ambient && ambient_flagged({name, p, ambient->change_ut, ambient->spread_ut, cancelled_ut},
                                                      in.ambient.threshold_ut);
      if (watch && flagged && attempt < in.ambient.remeasure) {
        ctx.log.info("sweep {} point {}: the ambient field moved (|d| {:.3f} uT, {:.3f} uT within the point): measured "
                     "again ({} of ambient.remeasure {})",
                     name, p, ambient->change_ut.norm(), ambient->spread_ut, attempt + 1, in.ambient.remeasure);
        continue;
      }
      const bool again = cancel && attempt == 0 && (!had_d || flagged);
      if (!again) break;
      ctx.log.info("sweep {} point {}: measured again with the ambient change just measured ({})", name, p,
                    had_d ? "the first left it uncancelled" : "the sweep's first point");
    }
    const auto sampling_end = clock.now();

    // A sensor that failed: an optional one is left out from here on (its points so far are
    // kept, and this point's rows of the others are recorded); any other stops the campaign.
    for (std::size_t i = points.size(); i-- > 0;) {
      if (!points[i].error) continue;
      const std::string what = what_of(points[i].error);
      if (!in.optional_sensors.count(sensors[i].name)) {
        throw hardware::HardwareError(
            "sensor " + sensors[i].name + " failed at sweep " + name + " point " + std::to_string(p) + ": " + what +
            ". The points recorded so far are kept: fix the sensor and resume the run (helmcal run --resume), or, "
            "to go on without it, mark it optional in the procedure (sensors: {" + sensors[i].name +
            ": {optional: true}}) and resume");
      }
      ctx.log.warn("sensor {} failed at sweep {} point {}: {}; it is optional: the campaign goes on without it "
                   "(its points so far are kept)",
                   sensors[i].name, name, p, what);
      out.dropped.push_back(sensors[i].name);
      sensors.erase(sensors.begin() + static_cast<std::ptrdiff_t>(i));
      points.erase(points.begin() + static_cast<std::ptrdiff_t>(i));
    }
    timing.ramp += settle_start - ramp_start;
    timing.settle += sampling_start - settle_start;
    timing.sampling += sampling_end - sampling_start;
    // The readback that ended the change (the coils settled, the status read with it): nothing
    // the driver does changes the current between it and the samples, and a request after them
    // would cost as much as the setpoint on a paced link (docs/modbus.md, requests per point).
    const Vec3 readback = lab.supply->settled_currents();
    std::string rows_csv;
    if (ambient) {
      const AmbientPointRecord record{name, p, ambient->change_ut, ambient->spread_ut, cancelled_ut};
      if (in.ambient.mode != AmbientPolicy::Mode::off && ambient_flagged(record, in.ambient.threshold_ut)) {
        ctx.log.warn("sweep {} point {}: the ambient field moved: |d| {:.3f} uT from the baseline{}, {:.3f} uT within "
                     "the point, beyond ambient.threshold_ut {:.3f} uT (flagged)",
                     name, p, ambient->change_ut.norm(),
                     cancel ? fmt::format(", {:.3f} uT from the d cancelled", (ambient->change_ut - cancelled_ut).norm()) : "",
                     ambient->spread_ut, in.ambient.threshold_ut);
      }
      out.ambient.push_back(record);
    }
    for (SensorPoint& sp : points) {
      for (auto& row : sp.rows) {
        row.readback_a = readback;
        if (ambient) {
          row.ambient_ut = ambient->change_ut;
          row.ambient_spread_ut = ambient->spread_ut;
        }
      }
      rows_csv += runfolder::to_csv(sp.rows);
    }

    // One sync per point: the journal record carries the rows, so an unsynced csv append is
    // enough (resume restores the csv from the journal).
    const auto storage_start = clock.now();
    ctx.control.record_point(index, name, p, rows_csv);
    timing.storage += clock.now() - storage_start;
    for (std::size_t i = 0; i < points.size(); ++i) out.sweeps[sensors[i].name].points.push_back(points[i].point);
    progress.point_done(p, target_sensor, points.front().rows.back().field_ut);
    ctx.control.notify([&](RunObserver& o) {
      o.on_point(point_event(progress, index, name, target_sensor, sensors, points, current, readback));
    });
    ctx.log.debug("point {} {}: target ({:.2f}, {:.2f}, {:.2f}) uT, I ({:.4f}, {:.4f}, {:.4f}) A", name, p,
                  target_sensor(0), target_sensor(1), target_sensor(2), current(0), current(1), current(2));
    ctx.control.point_done(index, p);
    timing.total += clock.now() - point_start;
    ++timing.points;
  }
  ctx.control.sync_measurements();
  progress.end_sweep();
  const std::string measurements_path = (std::filesystem::path(ctx.run_dir) / runfolder::MeasurementsFile::kFileName).string();
  ctx.control.notify([&](RunObserver& o) {
    o.on_sweep_end({index, name, static_cast<long>(out.sweeps[sensors.front().name].points.size()), measurements_path});
  });
  if (timing.points > 0) {
    std::string predicted;
    // A resumed sweep measures only part of its points: no comparison then.
    if (in.figures && done.empty()) {
      const double predicted_s = estimate_sweep_s(s, *in.figures);
      const double actual_s = std::chrono::duration<double>(timing.total).count();
      predicted = fmt::format("; predicted {:.1f} s, actual {:.1f} s ({:+.0f} %)", predicted_s, actual_s,
                              predicted_s > 0 ? 100.0 * (actual_s - predicted_s) / predicted_s : 0.0);
    }
    ctx.log.info("sweep {}: {}{}", name, timing.describe(), predicted);
  }
  out.timing = timing;
  // Points restored on resume came first in file order, but keep each sweep in point order.
  for (auto& entry : out.sweeps) {
    std::sort(entry.second.points.begin(), entry.second.points.end(),
              [](const calibration::PointSamples& a, const calibration::PointSamples& b) { return a.point < b.point; });
  }
  return out;
}

}  // namespace helmcal::sequencer

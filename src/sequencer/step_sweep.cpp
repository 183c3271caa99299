// sweep: n field vectors over the sphere in one fixture orientation. For target b (sensor frame)
// the coils command R b, so the currents are I = K^-1 (R b - E_hat): the orientation's flips.
// Each point's samples are on disk (in its journal record, fsync'd) before the next point starts.
#include <algorithm>
#include <filesystem>
#include <set>

#include "calibration/earth_field.hpp"
#include "calibration/sphere_points.hpp"
#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/progress.hpp"
#include "sequencer/step_runners.hpp"
#include "sequencer/sweep_order.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {

namespace {

PointEvent point_event(const Progress& progress, int index, const std::string& sweep,
                       const calibration::PointSamples& point, const Vec3& set_a, const Vec3& readback_a,
                       double sensor_rate_hz) {
  PointEvent e;
  e.step = index;
  e.sweep = sweep;
  e.point = point.point;
  e.sweep_done = progress.sweep_done();
  e.sweep_total = progress.sweep_total();
  e.points_done = progress.campaign_done();
  e.points_total = progress.campaign_total();
  e.sweep_eta_s = static_cast<double>(progress.sweep_eta().count());
  e.campaign_eta_s = static_cast<double>(progress.campaign_eta().count());
  e.target_sensor_ut = point.target_ut;
  for (const Vec3& r : point.readings_ut) e.measured_ut += r;
  if (!point.readings_ut.empty()) e.measured_ut /= static_cast<double>(point.readings_ut.size());
  e.set_a = set_a;
  e.readback_a = readback_a;
  e.sensor_rate_hz = sensor_rate_hz;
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
  SweepOutcome out;
  out.sweep = std::move(in.sweep);
  calibration::OrientationSweep& sweep = out.sweep;
  sweep.orientation = name;
  sweep.rotation = r;
  progress.begin_sweep(name, s.points, static_cast<long>(done.size()));
  ctx.log.info("sweep {}: {} points of {} uT, {} samples each, settle {} ms{}", name, s.points, s.field_ut, s.samples,
               s.settle.count(), done.empty() ? "" : ", resuming after " + std::to_string(done.size()) + " done");

  const double max_a = lab.supply->limits().max_current_a;
  const std::vector<long> order =
      sweep_visit_order(s, directions, in.coils.matrix_used_ut_per_a, in.coils.earth_field_ut,
                        in.figures ? relayed_channels(in.figures->supply) : std::array<bool, 3>{});
  Clock& clock = ctx.clock;
  SweepTiming timing;
  for (const long p : order) {
    if (done.count(p)) continue;
    const auto point_start = clock.now();
    ctx.control.safe_point("in sweep " + name + " before point " + std::to_string(p));
    const Vec3 target_sensor = s.field_ut * directions[static_cast<std::size_t>(p)];
    const Vec3 target_coil = r * target_sensor;
    const Vec3 current = calibration::compensation_currents_a(in.coils.matrix_used_ut_per_a, in.coils.earth_field_ut, target_coil);
    if (current.cwiseAbs().maxCoeff() > max_a) {
      throw JobError("sweep " + name + " point " + std::to_string(p) + " needs more than the supply's " +
                     std::to_string(max_a) + " A: the measured Earth field is larger than the config's "
                     "coils.earth_field_max_ut allows; lower field_ut or check the estimate");
    }
    ctx.control.outputs_on();
    const auto ramp_start = clock.now();
    lab.supply->set_currents(current);
    const auto settle_start = clock.now();
    ctx.control.sleep(s.settle);
    const auto sampling_start = clock.now();

    std::vector<runfolder::MeasurementRow> rows;
    calibration::PointSamples point{p, target_sensor, {}};
    Vec3 last = Vec3::Zero();
    std::chrono::system_clock::time_point first_time{}, last_time{};
    for (int k = 0; k < s.samples; ++k) {
      // The first sample is the first whose line began after the settle ended (what came before
      // is passed over, not flushed): on average half a period away, not the one and a half a
      // flush cost (it cut the line on its way, then the next was waited for). The rest follow it.
      const hardware::MagSample m = k == 0 ? lab.sensor->read_after(sampling_start, s.sample_timeout)
                                           : lab.sensor->read(s.sample_timeout);
      if (k == 0) first_time = m.time;
      last_time = m.time;
      runfolder::MeasurementRow row;
      row.orientation = name;
      row.point = p;
      row.sample = k;
      row.target_coil_ut = target_coil;
      row.target_sensor_ut = target_sensor;
      row.set_a = current;
      row.raw = m.raw;
      row.field_ut = m.field_ut;
      row.overflow = m.overflow;
      row.invalid = m.invalid || !m.field_ut.allFinite();
      row.time = iso_utc(m.time);
      if (!row.overflow && !row.invalid) point.readings_ut.push_back(m.field_ut);
      last = m.field_ut;
      rows.push_back(row);
    }
    const auto sampling_end = clock.now();
    timing.ramp += settle_start - ramp_start;
    timing.settle += sampling_start - settle_start;
    timing.sampling += sampling_end - sampling_start;
    const Vec3 readback = lab.supply->read_currents();
    for (auto& row : rows) row.readback_a = readback;

    // One sync per point: the journal record carries the rows, so an unsynced csv append is
    // enough (resume restores the csv from the journal).
    const double span_s = std::chrono::duration<double>(last_time - first_time).count();
    const double rate_hz = s.samples > 1 && span_s > 0 ? (s.samples - 1) / span_s : 0.0;
    const std::string rows_csv = runfolder::to_csv(rows);
    const auto storage_start = clock.now();
    ctx.control.record_point(index, name, p, rows_csv);
    timing.storage += clock.now() - storage_start;
    sweep.points.push_back(std::move(point));
    progress.point_done(p, target_sensor, last);
    ctx.control.notify([&](RunObserver& o) {
      o.on_point(point_event(progress, index, name, sweep.points.back(), current, readback, rate_hz));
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
    o.on_sweep_end({index, name, static_cast<long>(sweep.points.size()), measurements_path});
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
  // Points restored on resume came first in file order, but keep the sweep in point order.
  std::sort(sweep.points.begin(), sweep.points.end(),
            [](const calibration::PointSamples& a, const calibration::PointSamples& b) { return a.point < b.point; });
  return out;
}

}  // namespace helmcal::sequencer

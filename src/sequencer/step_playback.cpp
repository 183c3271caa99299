// playback: a field profile through the coils on its timestamps (docs/playback.md). For target b
// (fixture frame) the coils command R b, I = K^-1 (R b - E_hat), as sweeps do. Each update's row
// is fsync'd to playback.csv before the next update, so resume continues from the first update
// not on disk; every sensor sample read goes to playback_samples.csv (appended, not synced: it
// is the raw stream, the rows carry the reading of each update). The ambient field is measured
// with the coils off before and after, and its drift written to playback.json.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <vector>

#include "common/percentile.hpp"
#include "calibration/earth_field.hpp"
#include "common/durable_file.hpp"
#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "playback/profile.hpp"
#include "playback/profile_check.hpp"
#include "runfolder/cage_age.hpp"
#include "runfolder/playback_file.hpp"
#include "runfolder/playback_rows_file.hpp"
#include "sequencer/ambient_change.hpp"
#include "sequencer/campaign_estimate.hpp"
#include "sequencer/reference_average.hpp"
#include "sequencer/step_runners.hpp"
#include "sequencer/playback_calibration.hpp"
#include "sequencer/playback_pace.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {
namespace {

namespace fs = std::filesystem;

// With a calibration to check, each model adds its corrected reading and its error against the
// target (fixture frame) after the fixed columns: scalar_x_ut,...,scalar_error_x_ut,...
// With a monitor, the ambient change at each update comes last.
std::string header_text(const std::vector<playback::SensorModel>& models, bool with_ambient) {
  std::vector<std::string> methods;
  for (const auto& m : models) methods.push_back(m.method);
  return runfolder::playback_rows_header(methods, with_ambient);
}

runfolder::PlaybackCalibrationMethod method_record(const std::string& method, const playback::CheckStats& st) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {.method = method,
          .updates = st.updates,
          .rms_ut = st.rms_ut,
          .max_abs_ut = st.max_abs_ut,
          .rms_norm_ut = st.rms_norm_ut,
          .heading_rms_deg = st.heading ? st.heading->rms_deg : nan,
          .heading_max_deg = st.heading ? st.heading->max_deg : nan};
}

double seconds_between(std::chrono::system_clock::time_point from, std::chrono::system_clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

}  // namespace

void run_playback(int index, const PlaybackStep& s, const PlaybackInputs& in, StepContext& ctx) {
  const EngineLab& lab = ctx.lab;
  const CoilModel& coils = in.coils;
  if (in.cage) {
    const double age_h = runfolder::age_hours(in.cage->time, ctx.clock.wall_now());
    if (age_h > s.max_age_h) {
      ctx.log.warn("playback: the cage file {} is {:.1f} h old, older than max_age_h {} h: the Earth field and K may "
                   "have drifted since; play without --cage to measure them again",
                   in.cage_path, age_h, s.max_age_h);
    }
  }
  const playback::Profile profile = playback::read_profile_csv(s.profile);
  // The calibration to check in the loop, read before anything moves (check_physics refused a bad
  // one already; this one changed since).
  PlaybackCalibration check;
  if (!s.calibration.empty()) {
    try {
      check = read_playback_calibration(s.calibration);
    } catch (const InputError& e) {
      throw JobError(fmt::format("playback: {}", e.what()));
    }
    for (const std::string& note : check.notes) ctx.log.warn("playback: {}", note);
  }
  const Mat3 r = hardware::rotation(s.orientation);
  const hardware::SupplyLimits& limits = lab.supply->limits();

  // The check again, now with the measured E_hat and K: a profile that fits the bound fits here
  // unless the estimate is off; say so as a job failure, not as bad input.
  playback::SupplyEnvelope envelope;
  envelope.coil_matrix_ut_per_a = coils.matrix_used_ut_per_a;
  envelope.max_current_a = limits.max_current_a;
  envelope.max_slew_a_per_s =
      limits.max_slew_a_per_s > 0 ? limits.max_slew_a_per_s : std::numeric_limits<double>::infinity();
  envelope.config_path = ctx.config_path;
  try {
    playback::check_profile(profile, envelope, {.earth_field_ut = coils.earth_field_ut, .earth_field_max_ut = 0.0},
                            {.speed = s.speed, .fixture_to_coil = r});
    // The schedule against the driver's requests, with the relays' flips where these currents
    // (with E_hat, not the profile alone) change sign.
    if (in.figures) {
      check_playback_pace(playback_plan(profile, s.loop, s.speed, coils.matrix_used_ut_per_a, r, coils.earth_field_ut),
                          in.figures->supply, in.figures->reference_rate_hz,
                          ctx.config_path);
    }
  } catch (const InputError& e) {
    throw JobError(fmt::format("playback with the measured Earth field and coil matrix: {}", e.what()));
  }

  const fs::path dir(ctx.run_dir);
  const std::string rows_path = (dir / runfolder::PlaybackRowsFile::kFileName).string();
  const std::string samples_path = (dir / runfolder::PlaybackSamplesFile::kFileName).string();
  // The updates on disk: a cut last row (a crash mid-append) is dropped from the file.
  const long first = runfolder::repair_playback_rows(rows_path);
  const long per_loop = static_cast<long>(profile.samples.size());
  const long total = per_loop * s.loop;
  // A loop restarts one (last) interval after the profile's end.
  const double last_interval_s =
      per_loop > 1 ? profile.samples.back().t_s - profile.samples[per_loop - 2].t_s : 1.0;
  const double loop_period_s = profile.duration_s() + last_interval_s;
  const auto scheduled_s = [&](long u) {
    return ((u / per_loop) * loop_period_s + profile.samples[static_cast<std::size_t>(u % per_loop)].t_s) / s.speed;
  };
  ctx.log.info("playback {}: {} updates ({} x {}), {:.1f} s at speed {}{}", s.profile, total, s.loop, per_loop,
               scheduled_s(total - 1), s.speed, first > 0 ? fmt::format(", resuming at update {}", first) : "");

  // Ambient at the start, coils off.
  ctx.control.outputs_off("ambient field before the playback");
  const Vec3 ambient_start = read_reference(ctx, s.ambient_samples, Millis(200)).mean_ut;
  // With --cage, how far the ambient field has moved since the cage was characterised. E_hat is
  // the field the reference reads with the coils off, so the two compare directly.
  std::optional<Vec3> drift_since_cage;
  if (in.cage) {
    drift_since_cage = ambient_start - in.cage->earth_field_ut;
    ctx.log.info("playback: ambient now - E_hat of {} ({}) = ({:.3f}, {:.3f}, {:.3f}) uT, |{:.3f}| uT",
                 in.cage_path, in.cage->time, (*drift_since_cage)(0), (*drift_since_cage)(1),
                 (*drift_since_cage)(2), drift_since_cage->norm());
  }

  AppendFile rows_file(rows_path);
  AppendFile samples_file(samples_path);
  const bool with_ambient = lab.monitor && coils.monitor;
  const bool cancel = with_ambient && in.ambient.mode == AmbientPolicy::Mode::cancel;
  AmbientFilter filter(in.ambient.filter_s);
  if (rows_file.size() == 0) rows_file.append_synced(header_text(check.models, with_ambient));
  if (samples_file.size() == 0) samples_file.append_unsynced(runfolder::playback_samples_header());

  Clock& clock = ctx.clock;
  // The playback's time origin: steady for scheduling, wall for the instruments' time stamps. On
  // resume the schedule continues where the disk ends.
  auto origin = clock.now() - std::chrono::duration_cast<Clock::Duration>(std::chrono::duration<double>(scheduled_s(first)));
  auto wall_origin = clock.wall_now() - std::chrono::duration_cast<std::chrono::system_clock::duration>(
                                            std::chrono::duration<double>(scheduled_s(first)));
  const auto since_origin_s = [&](Clock::SteadyTime t) { return std::chrono::duration<double>(t - origin).count(); };
  const auto log_sample = [&](long update, const hardware::MagSample& m) {
    samples_file.append_unsynced(runfolder::to_csv(runfolder::PlaybackSampleRow{
        update, seconds_between(wall_origin, m.time), m.field_ut, m.overflow, m.invalid}));
  };
  // Reading stops this long before each update, for the read's own return and the wake-up.
  const auto read_guard = std::chrono::duration_cast<Clock::Duration>(Millis(5));

  std::vector<double> lateness_s;
  // The tracking error kept as a running sum (in update order, as a sum over a list would add them).
  double tracking_sum_sq = 0.0;
  long tracking_count = 0;
  // Per model the corrected readings; the targets they are compared with are the same for every
  // model (one per usable reading).
  std::vector<std::vector<Vec3>> corrected_ut(check.models.size());
  std::vector<Vec3> applied_ut;
  for (long u = first; u < total; ++u) {
    const playback::ProfileSample& sample = profile.samples[static_cast<std::size_t>(u % per_loop)];
    // A pause stops the clock of the playback: its time is added to the origin.
    const auto before_safe = clock.now();
    ctx.control.safe_point(fmt::format("in playback before update {}", u));
    const auto paused = clock.now() - before_safe;
    if (paused > Millis(100)) {
      origin += paused;
      wall_origin += std::chrono::duration_cast<std::chrono::system_clock::duration>(paused);
    }
    const auto deadline = origin + std::chrono::duration_cast<Clock::Duration>(std::chrono::duration<double>(scheduled_s(u)));
    // Until just before the update, keep reading the sensor's stream; then sleep to the time. Each
    // read may wait only for the time left before the update: a read with the full sample timeout
    // started just before it overran the schedule by up to that timeout whenever the next sample
    // came late. A sensor that sends nothing in the window is not a fault here; the read after
    // the update, with the full timeout, is the one that reports a stalled stream.
    if (u > first) {
      const auto stop_reading = deadline - read_guard;
      while (true) {
        ctx.control.throw_if_aborted();
        const auto left = std::chrono::duration_cast<Millis>(stop_reading - clock.now());
        if (left < Millis(1)) break;
        try {
          log_sample(u - 1, lab.sensor->read(std::min(left, s.sample_timeout)));
        } catch (const hardware::HardwareError&) {
          break;
        }
      }
    }
    while (clock.now() < deadline) {
      ctx.control.throw_if_aborted();
      clock.sleep_until(std::min(deadline, clock.now() + Millis(20)));
    }
    ctx.control.outputs_on();
    const double t_actual_s = since_origin_s(clock.now());
    const Vec3 target_coil = r * sample.field_ut;
    // ambient: cancel: each update takes out the filtered d of the monitor's samples so far, the
    // last of them taken at the update before. When the monitor's sample at this update shows d
    // more than the threshold from what was cancelled (a step's edge since the update before),
    // the update is set once more with it, and its readings are taken again.
    Vec3 current, readback;
    hardware::MagSample ref, sensor;
    std::optional<Vec3> ambient;
    for (int attempt = 0;; ++attempt) {
      const Vec3 cancelled_ut = cancel ? filter.value_ut() : Vec3::Zero();
      current = calibration::compensation_currents_a(coils.matrix_used_ut_per_a, coils.earth_field_ut + cancelled_ut,
                                                     target_coil);
      lab.supply->set_currents(current);
      readback = lab.supply->read_currents();
      // The readings of the update: of each instrument the first sample whose line began after the
      // update settled, those before it passed over (MagSample::arrived_after, on this clock). So
      // a sample that waited in the line's buffer, like those measured with the coils off for the
      // ambient field before the first update (a 38 uT error in the calibration check when read
      // as new), is never taken for this update's, and nothing is flushed at any update.
      const auto settled = clock.now();
      ref = lab.reference->read_after(settled, s.sample_timeout);
      sensor = lab.sensor->read_after(settled, s.sample_timeout);
      // The monitor's sample is the first begun after both readings came in, so that it brackets
      // them with the one the correction used: a step's edge anywhere between the two is seen here
      // and the update taken again. Read beside the readings instead (on its own thread from the
      // settle on), it missed every edge that fell between it and the reference's later sample
      // (docs/ambient.md, "Cancelling"). It costs at most one monitor period per update.
      if (with_ambient) {
        const hardware::MagSample m = lab.monitor->read_after(clock.now(), s.sample_timeout);
        ambient = ambient_change_ut(*coils.monitor, m.field_ut, current);
        filter.add(*ambient, filter_time_s(m));
      }
      if (!cancel || attempt > 0 || (*ambient - cancelled_ut).norm() <= in.ambient.threshold_ut) break;
      ctx.log.info("playback update {}: set again with the ambient change just measured (|d| moved {:.3f} uT since "
                   "the update before)",
                   u, (*ambient - cancelled_ut).norm());
    }
    log_sample(u, sensor);

    // The calibration check: a reading the chip flagged (overflow, invalid) says nothing of the
    // calibration, so it is written as nan and left out of the figures.
    std::vector<runfolder::PlaybackCheckValues> check_columns;
    const bool sensor_usable = !sensor.overflow && !sensor.invalid && sensor.field_ut.allFinite();
    for (std::size_t m = 0; m < check.models.size(); ++m) {
      const Vec3 corrected = sensor_usable ? playback::corrected_ut(check.models[m], sensor.field_ut)
                                           : Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
      const Vec3 error = corrected - sample.field_ut;
      check_columns.push_back({corrected, error});
      if (sensor_usable) corrected_ut[m].push_back(corrected);
    }
    if (sensor_usable && !check.models.empty()) applied_ut.push_back(sample.field_ut);
    rows_file.append_synced(runfolder::to_csv(runfolder::PlaybackRow{
        u, scheduled_s(u), t_actual_s, sample.field_ut, current, readback, seconds_between(wall_origin, ref.time),
        ref.field_ut, seconds_between(wall_origin, sensor.time), sensor.field_ut, u / per_loop, sample.line,
        check_columns, ambient}));
    lateness_s.push_back(t_actual_s - scheduled_s(u));
    const double tracking_sq = (ref.field_ut - target_coil).squaredNorm();
    tracking_sum_sq += tracking_sq;
    ++tracking_count;
    PlaybackEvent event;
    event.update = u;
    event.updates_total = total;
    event.t_s = scheduled_s(u);
    event.target_ut = target_coil;
    event.reference_ut = ref.field_ut;
    event.sensor_ut = sensor.field_ut;
    event.set_a = current;
    event.readback_a = readback;
    event.tracking_ut = std::sqrt(tracking_sq);
    event.tracking_rms_ut = std::sqrt(tracking_sum_sq / static_cast<double>(tracking_count));
    ctx.control.notify([&](RunObserver& o) { o.on_playback_update(event); });
    ctx.control.point_done(index, u);
  }
  samples_file.sync();

  // Ambient at the end, coils off, and its drift over the playback.
  ctx.control.outputs_off("ambient field after the playback");
  const Vec3 ambient_end = read_reference(ctx, s.ambient_samples, Millis(200)).mean_ut;
  const Vec3 drift = ambient_end - ambient_start;
  const double tracking_rms_ut =
      tracking_count == 0 ? 0.0 : std::sqrt(tracking_sum_sq / static_cast<double>(tracking_count));
  std::vector<double> jitter_abs;
  for (double v : lateness_s) jitter_abs.push_back(std::abs(v));
  runfolder::PlaybackFile out;
  out.profile = s.profile;
  out.speed = s.speed;
  out.loop = s.loop;
  out.updates = total;
  out.updates_this_invocation = static_cast<long>(lateness_s.size());
  out.fixture_to_coil = r;
  out.ambient_start_ut = ambient_start;
  out.ambient_end_ut = ambient_end;
  out.ambient_drift_ut = drift;
  out.ambient_drift_norm_ut = drift.norm();
  out.tracking_rms_ut = tracking_rms_ut;
  out.timing_error_p99_ms = 1000.0 * percentile(jitter_abs, 0.99);
  out.timing_error_max_ms = 1000.0 * percentile(jitter_abs, 1.0);
  out.time = iso_utc_now(clock);
  if (in.cage) {
    out.cage = runfolder::PlaybackCage{.file = in.cage_path,
                                       .time = in.cage->time,
                                       .earth_field_ut = in.cage->earth_field_ut,
                                       .drift_ut = *drift_since_cage};
  }
  if (!check.models.empty()) {
    runfolder::PlaybackCalibrationCheck c{.file = s.calibration, .methods = {}};
    for (std::size_t m = 0; m < check.models.size(); ++m) {
      const playback::CheckStats st = playback::check_stats(corrected_ut[m], applied_ut);
      c.methods.push_back(method_record(check.models[m].method, st));
      ctx.log.info("playback: {} calibration {} against the applied field: error rms ({:.4f}, {:.4f}, {:.4f}) uT, "
                   "|{:.4f}| uT; heading rms {:.2f} deg, worst {:.2f} deg over {} updates",
                   check.models[m].method, s.calibration, st.rms_ut(0), st.rms_ut(1), st.rms_ut(2), st.rms_norm_ut,
                   c.methods.back().heading_rms_deg, c.methods.back().heading_max_deg, st.updates);
    }
    out.calibration_check = c;
  }
  write_file_atomically((dir / runfolder::PlaybackFile::kFileName).string(), runfolder::file_text(out));
  ctx.log.info("playback: {} updates, tracking (reference - target) {:.4f} uT rms, timing p99 {:.2f} ms, max {:.2f} ms; "
               "ambient drift ({:.3f}, {:.3f}, {:.3f}) uT",
               lateness_s.size(), tracking_rms_ut, 1000.0 * percentile(jitter_abs, 0.99),
               1000.0 * percentile(jitter_abs, 1.0), drift(0), drift(1), drift(2));
}

}  // namespace helmcal::sequencer

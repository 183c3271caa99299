// earth_field: the reversed-current estimate of E and K with the reference at the centre, its
// checks, and a verification of the compensation with a few test vectors (zero among them). With
// a monitor, the same reversals give its baseline E_m and coil matrix K_m at its own place: read
// in the same settled windows as the reference, so d(t) = m(t) - K_m I(t) - E_m is zero then.
// When the monitor is the reference itself (`monitor: {use: reference}`), it cannot be at both
// places: once E, K and the verification are done at the centre, the operator moves it to the
// monitor's place and the reversals are run again there for E_m and K_m.
#include <Eigen/LU>
#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "common/durable_file.hpp"
#include "runfolder/earth_field_file.hpp"
#include "runfolder/cage_file.hpp"
#include "sequencer/journal.hpp"
#include "runfolder/json_values.hpp"
#include "sequencer/reference_average.hpp"
#include "sequencer/step_runners.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
// The monitor's samples per reading: as many as it gives in the time the reference's take, at
// least three for a standard error.
int monitor_samples_for(int reference_samples, const hardware::Magnetometer& reference,
                        const hardware::Magnetometer& monitor) {
  const double ratio = reference.rate_hz() > 0 ? monitor.rate_hz() / reference.rate_hz() : 1.0;
  return std::max(3, static_cast<int>(std::lround(reference_samples * ratio)));
}

// One reversal's mean into its axis's reading (the + or - side by the current's sign) and its record.
void record_reversal(int axis, double current_a, const ReferenceAverage& a, calibration::ReversalReading& reading,
                     std::vector<runfolder::ReversalRecord>& records) {
  (current_a > 0 ? reading.plus_ut : reading.minus_ut) = a.mean_ut;
  (current_a > 0 ? reading.plus_sem_ut : reading.minus_sem_ut) = a.sem_ut;
  records.push_back({hardware::kAxisNames[axis], current_a, a.mean_ut, a.sem_ut, a.used});
}

// The reference, moved to the monitor's place, reads the reversals again there: E_m and K_m.
void run_reversals_at_monitor_place(const EarthFieldStep& s, StepContext& ctx,
                                    std::array<calibration::ReversalReading, 3>& monitor_axes,
                                    runfolder::MonitorBaselineRecord& monitor_file) {
  const EngineLab& lab = ctx.lab;
  const Vec3& p = lab.monitor_position_m;
  ctx.control.move_reference(
      fmt::format("Move the reference magnetometer to its monitoring place, ({:.3f}, {:.3f}, {:.3f}) m from the coil "
                  "centre in the coil frame (the lab config's monitor: use: reference), keeping its axes as they were "
                  "at the centre; it stays there for the rest of the campaign",
                  p(0), p(1), p(2)),
      p);
  ctx.control.outputs_on();
  for (int j = 0; j < 3; ++j) {
    auto& m = monitor_axes[j];
    m.current_a = s.current_a;
    for (int sign : {+1, -1}) {
      ctx.control.safe_point("in the Earth-field estimate at the monitor's place");
      Vec3 current = Vec3::Zero();
      current(j) = sign * s.current_a;
      lab.supply->set_currents(current);
      const ReferenceAverage a = read_reference(ctx, s.samples, s.settle);
      record_reversal(j, current(j), a, m, monitor_file.reversals);
      ctx.log.info("earth_field: at the monitor's place, axis {} {:+.3f} A -> ({:.3f}, {:.3f}, {:.3f}) uT",
                   hardware::kAxisNames[j], current(j), a.mean_ut(0), a.mean_ut(1), a.mean_ut(2));
    }
  }
  lab.supply->set_currents(Vec3::Zero());
}
}  // namespace

EarthFieldOutcome run_earth_field(const EarthFieldStep& s, StepContext& ctx) {
  const EngineLab& lab = ctx.lab;
  if (!lab.reference) {
    throw JobError("earth_field needs the reference magnetometer, and the lab config has none: add a reference "
                   "section to the config");
  }
  ctx.control.outputs_on();
  std::array<calibration::ReversalReading, 3> axes;
  std::array<calibration::ReversalReading, 3> monitor_axes;
  runfolder::EarthFieldFile file;
  runfolder::MonitorBaselineRecord monitor_file;
  // A separate monitor is read beside the reference; the reference as the monitor, after the move.
  const bool separate_monitor = lab.monitor && !lab.monitor_is_reference;
  const int monitor_samples = !lab.monitor             ? 0
                              : lab.monitor_is_reference ? s.samples
                                                         : monitor_samples_for(s.samples, *lab.reference, *lab.monitor);
  for (int j = 0; j < 3; ++j) {
    auto& r = axes[j];
    r.current_a = s.current_a;
    for (int sign : {+1, -1}) {
      ctx.control.safe_point("in the Earth-field estimate");
      Vec3 current = Vec3::Zero();
      current(j) = sign * s.current_a;
      lab.supply->set_currents(current);
      ReferenceAverage a;
      if (separate_monitor) {
        const ReferenceAndMonitor both = read_reference_and_monitor(ctx, s.samples, monitor_samples, s.settle);
        a = both.reference;
        monitor_axes[j].current_a = s.current_a;
        record_reversal(j, current(j), both.monitor, monitor_axes[j], monitor_file.reversals);
      } else {
        a = read_reference(ctx, s.samples, s.settle);
      }
      record_reversal(j, current(j), a, r, file.reversals);
      ctx.log.info("earth_field: axis {} {:+.3f} A -> ({:.3f}, {:.3f}, {:.3f}) uT", hardware::kAxisNames[j], current(j),
                   a.mean_ut(0), a.mean_ut(1), a.mean_ut(2));
    }
  }
  const calibration::EarthFieldEstimate est = calibration::estimate_earth_field(axes);
  calibration::EarthFieldBounds bounds;
  bounds.earth_field_max_ut = lab.earth_field_max_ut;
  bounds.matrix_tolerance = s.matrix_tolerance;
  bounds.max_cross_coupling = s.max_cross_coupling;
  std::vector<calibration::Check> checks = calibration::check_earth_field(est, lab.configured_matrix_ut_per_a, bounds);

  EarthFieldOutcome outcome;
  outcome.estimate = est;
  outcome.coils.earth_field_ut = est.earth_field_ut;
  outcome.coils.matrix_used_ut_per_a = s.use_estimated_matrix ? est.coil_matrix_ut_per_a : lab.configured_matrix_ut_per_a;
  const CoilModel& coils = outcome.coils;
  ctx.control.notify([&](RunObserver& o) { o.on_earth_field(est.earth_field_ut, est.earth_field_sigma_ut); });
  ctx.log.info("earth_field: E = ({:.3f}, {:.3f}, {:.3f}) +- ({:.3f}, {:.3f}, {:.3f}) uT", est.earth_field_ut(0),
               est.earth_field_ut(1), est.earth_field_ut(2), est.earth_field_sigma_ut(0), est.earth_field_sigma_ut(1),
               est.earth_field_sigma_ut(2));

  // Verification: command test vectors with the compensation and read what the reference sees.
  double max_error = 0.0;
  const bool matrix_usable = std::abs(coils.matrix_used_ut_per_a.determinant()) > 1e-9;
  if (matrix_usable) {
    for (const Vec3& target : s.verify_ut) {
      ctx.control.safe_point("in the Earth-field verification");
      const Vec3 current = calibration::compensation_currents_a(coils.matrix_used_ut_per_a, coils.earth_field_ut, target);
      if (current.cwiseAbs().maxCoeff() > lab.supply->limits().max_current_a) {
        throw JobError("earth_field: verifying " + runfolder::vec3_json(target).dump() + " uT needs " +
                       runfolder::vec3_json(current).dump() + " A, beyond the supply's limit: the measured field is larger "
                       "than coils.earth_field_max_ut allows for");
      }
      lab.supply->set_currents(current);
      const ReferenceAverage a = read_reference(ctx, s.samples, s.settle);
      const Vec3 error = a.mean_ut - target;
      max_error = std::max(max_error, error.norm());
      file.verification.push_back({target, a.mean_ut, error, current});
      ctx.log.info("earth_field: verify ({:.1f}, {:.1f}, {:.1f}) uT: error {:.3f} uT", target(0), target(1), target(2),
                   error.norm());
    }
  }
  lab.supply->set_currents(Vec3::Zero());
  checks.push_back({"verification", matrix_usable && max_error <= s.max_error_ut,
                    "largest field error " + std::to_string(max_error) + " uT over " +
                        std::to_string(s.verify_ut.size()) + " vectors, limit " + std::to_string(s.max_error_ut) +
                        " uT (max_error_ut)"});
  outcome.max_verification_error_ut = max_error;

  // The operator is not asked to move the reference for a run that stops at a failed check.
  const bool stops = s.fail_on_check &&
                     std::any_of(checks.begin(), checks.end(), [](const calibration::Check& c) { return !c.passed; });
  const bool move_reference = lab.monitor_is_reference && !stops;
  if (move_reference) run_reversals_at_monitor_place(s, ctx, monitor_axes, monitor_file);
  if (separate_monitor || move_reference) {
    const calibration::EarthFieldEstimate m = calibration::estimate_earth_field(monitor_axes);
    outcome.coils.monitor = MonitorBaseline{m.earth_field_ut, m.coil_matrix_ut_per_a};
    monitor_file.position_m = lab.monitor_position_m;
    monitor_file.earth_field_ut = m.earth_field_ut;
    monitor_file.earth_field_sigma_ut = m.earth_field_sigma_ut;
    monitor_file.coil_matrix_ut_per_a = m.coil_matrix_ut_per_a;
    monitor_file.coil_matrix_sigma_ut_per_a = m.coil_matrix_sigma_ut_per_a;
    monitor_file.samples = monitor_samples;
    monitor_file.is_reference = lab.monitor_is_reference;
    file.monitor = monitor_file;
    ctx.log.info("earth_field: {} E_m = ({:.3f}, {:.3f}, {:.3f}) +- ({:.4f}, {:.4f}, {:.4f}) uT, K_m diagonal "
                 "({:.3f}, {:.3f}, {:.3f}) uT/A",
                 lab.monitor_is_reference ? "the reference as the monitor" : "monitor", m.earth_field_ut(0),
                 m.earth_field_ut(1), m.earth_field_ut(2), m.earth_field_sigma_ut(0), m.earth_field_sigma_ut(1),
                 m.earth_field_sigma_ut(2), m.coil_matrix_ut_per_a(0, 0),
                 m.coil_matrix_ut_per_a(1, 1), m.coil_matrix_ut_per_a(2, 2));
  }

  file.earth_field_ut = est.earth_field_ut;
  file.earth_field_sigma_ut = est.earth_field_sigma_ut;
  file.coil_matrix_ut_per_a = est.coil_matrix_ut_per_a;
  file.configured_matrix_ut_per_a = lab.configured_matrix_ut_per_a;
  file.matrix_used = s.use_estimated_matrix ? "estimated" : "configured";
  file.reversal_current_a = s.current_a;
  file.samples = s.samples;
  file.settle_s = s.settle.count() / 1000.0;
  file.max_verification_error_ut = max_error;
  file.checks = checks;
  file.time = iso_utc_now(ctx.clock);
  write_file_atomically((fs::path(ctx.run_dir) / runfolder::EarthFieldFile::kFileName).string(),
                                runfolder::file_text(file));

  // What a later `helmcal play --cage` needs to skip this step (docs/playback.md).
  runfolder::CageFile cage;
  cage.earth_field_ut = est.earth_field_ut;
  cage.earth_field_sigma_ut = est.earth_field_sigma_ut;
  cage.coil_matrix_ut_per_a = est.coil_matrix_ut_per_a;
  cage.coil_matrix_sigma_ut_per_a = est.coil_matrix_sigma_ut_per_a;
  cage.matrix_used_ut_per_a = coils.matrix_used_ut_per_a;
  cage.matrix_used = file.matrix_used;
  cage.time = file.time;
  cage.lab_config = ctx.config_path;
  cage.lab_config_hash = text_hash(ctx.config_text);
  write_file_atomically((fs::path(ctx.run_dir) / runfolder::CageFile::kFileName).string(),
                        runfolder::file_text(cage));

  outcome.checks = checks;
  return outcome;
}

void enforce_earth_field_checks(const EarthFieldStep& s, const EarthFieldOutcome& outcome, spdlog::logger& log) {
  for (const auto& c : outcome.checks) {
    if (c.passed) continue;
    if (s.fail_on_check) {
      throw JobError("earth_field check '" + c.name + "' failed: " + c.detail +
                     " (see earth_field.json; set on_check_failure: warn to go on regardless)");
    }
    log.warn("earth_field check '{}' failed: {}", c.name, c.detail);
  }
}

}  // namespace helmcal::sequencer

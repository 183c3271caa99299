// earth_field: the reversed-current estimate of E and K with the reference at the centre, its
// checks, and a verification of the compensation with a few test vectors (zero among them).
#include <Eigen/LU>

#include <cmath>
#include <filesystem>

#include "common/error.hpp"
#include "hardware/hardware_error.hpp"
#include "common/durable_file.hpp"
#include "runfolder/earth_field_file.hpp"
#include "sequencer/engine.hpp"
#include "runfolder/cage_file.hpp"
#include "sequencer/journal.hpp"
#include "runfolder/json_values.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::sequencer {

namespace fs = std::filesystem;
using nlohmann::json;

Engine::Averaged Engine::read_reference(int samples, Millis settle) {
  sleep_interruptible(settle);
  // Samples from the first whose line began after the settle (the earlier ones are passed over).
  const auto settled = options_.clock->now();
  Averaged out;
  Vec3 sum = Vec3::Zero(), sum_sq = Vec3::Zero();
  int attempts = 0;
  bool first = true;
  while (out.used < samples) {
    const hardware::MagSample s = first ? lab_.reference->read_after(settled, Millis(3000)) : lab_.reference->read(Millis(3000));
    first = false;
    if (s.invalid || s.overflow || !s.field_ut.allFinite()) {
      if (++attempts > 3 * samples + 10) {
        throw hardware::HardwareError(lab_.reference->describe() + ": too many unusable samples: check the reference "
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
  notify([&](RunObserver& o) { o.on_reading({"reference", out.mean_ut, lab_.reference->rate_hz()}); });
  if (out.used > 1) {
    const Vec3 var = ((sum_sq - n * out.mean_ut.cwiseProduct(out.mean_ut)) / (n - 1)).cwiseMax(0.0);
    out.sem_ut = (var / n).cwiseSqrt();
  }
  return out;
}

void Engine::step_earth_field(int index, const EarthFieldStep& s) {
  (void)index;
  if (!lab_.reference) {
    throw JobError("earth_field needs the reference magnetometer, and the lab config has none: add a reference "
                   "section to the config");
  }
  ensure_active();
  std::array<calibration::ReversalReading, 3> axes;
  runfolder::EarthFieldFile file;
  for (int j = 0; j < 3; ++j) {
    auto& r = axes[j];
    r.current_a = s.current_a;
    for (int sign : {+1, -1}) {
      safe_point("in the Earth-field estimate");
      Vec3 current = Vec3::Zero();
      current(j) = sign * s.current_a;
      lab_.supply->set_currents(current);
      const Averaged a = read_reference(s.samples, s.settle);
      (sign > 0 ? r.plus_ut : r.minus_ut) = a.mean_ut;
      (sign > 0 ? r.plus_sem_ut : r.minus_sem_ut) = a.sem_ut;
      file.reversals.push_back({hardware::kAxisNames[j], current(j), a.mean_ut, a.sem_ut, a.used});
      log_->info("earth_field: axis {} {:+.3f} A -> ({:.3f}, {:.3f}, {:.3f}) uT", hardware::kAxisNames[j], current(j),
                 a.mean_ut(0), a.mean_ut(1), a.mean_ut(2));
    }
  }
  const calibration::EarthFieldEstimate est = calibration::estimate_earth_field(axes);
  calibration::EarthFieldBounds bounds;
  bounds.earth_field_max_ut = lab_.earth_field_max_ut;
  bounds.matrix_tolerance = s.matrix_tolerance;
  bounds.max_cross_coupling = s.max_cross_coupling;
  std::vector<calibration::Check> checks = calibration::check_earth_field(est, lab_.configured_matrix_ut_per_a, bounds);

  earth_field_ut_ = est.earth_field_ut;
  matrix_used_ut_per_a_ = s.use_estimated_matrix ? est.coil_matrix_ut_per_a : lab_.configured_matrix_ut_per_a;
  have_earth_field_ = true;
  notify([&](RunObserver& o) { o.on_earth_field(est.earth_field_ut, est.earth_field_sigma_ut); });
  log_->info("earth_field: E = ({:.3f}, {:.3f}, {:.3f}) +- ({:.3f}, {:.3f}, {:.3f}) uT", est.earth_field_ut(0),
             est.earth_field_ut(1), est.earth_field_ut(2), est.earth_field_sigma_ut(0), est.earth_field_sigma_ut(1),
             est.earth_field_sigma_ut(2));

  // Verification: command test vectors with the compensation and read what the reference sees.
  double max_error = 0.0;
  const bool matrix_usable = std::abs(matrix_used_ut_per_a_.determinant()) > 1e-9;
  if (matrix_usable) {
    for (const Vec3& target : s.verify_ut) {
      safe_point("in the Earth-field verification");
      const Vec3 current = calibration::compensation_currents_a(matrix_used_ut_per_a_, earth_field_ut_, target);
      if (current.cwiseAbs().maxCoeff() > lab_.supply->limits().max_current_a) {
        throw JobError("earth_field: verifying " + runfolder::vec3_json(target).dump() + " uT needs " +
                       runfolder::vec3_json(current).dump() + " A, beyond the supply's limit: the measured field is larger "
                       "than coils.earth_field_max_ut allows for");
      }
      lab_.supply->set_currents(current);
      const Averaged a = read_reference(s.samples, s.settle);
      const Vec3 error = a.mean_ut - target;
      max_error = std::max(max_error, error.norm());
      file.verification.push_back({target, a.mean_ut, error, current});
      log_->info("earth_field: verify ({:.1f}, {:.1f}, {:.1f}) uT: error {:.3f} uT", target(0), target(1), target(2),
                 error.norm());
    }
  }
  lab_.supply->set_currents(Vec3::Zero());
  checks.push_back({"verification", matrix_usable && max_error <= s.max_error_ut,
                    "largest field error " + std::to_string(max_error) + " uT over " +
                        std::to_string(s.verify_ut.size()) + " vectors, limit " + std::to_string(s.max_error_ut) +
                        " uT (max_error_ut)"});
  summary_.earth_field = est;
  summary_.max_verification_error_ut = max_error;

  file.earth_field_ut = est.earth_field_ut;
  file.earth_field_sigma_ut = est.earth_field_sigma_ut;
  file.coil_matrix_ut_per_a = est.coil_matrix_ut_per_a;
  file.configured_matrix_ut_per_a = lab_.configured_matrix_ut_per_a;
  file.matrix_used = s.use_estimated_matrix ? "estimated" : "configured";
  file.reversal_current_a = s.current_a;
  file.samples = s.samples;
  file.settle_s = s.settle.count() / 1000.0;
  file.max_verification_error_ut = max_error;
  file.checks = checks;
  file.time = iso_utc_now(*options_.clock);
  write_file_atomically((fs::path(options_.run_dir) / runfolder::EarthFieldFile::kFileName).string(),
                                runfolder::file_text(file));

  // What a later `helmcal play --cage` needs to skip this step (docs/playback.md).
  runfolder::CageFile cage;
  cage.earth_field_ut = est.earth_field_ut;
  cage.earth_field_sigma_ut = est.earth_field_sigma_ut;
  cage.coil_matrix_ut_per_a = est.coil_matrix_ut_per_a;
  cage.coil_matrix_sigma_ut_per_a = est.coil_matrix_sigma_ut_per_a;
  cage.matrix_used_ut_per_a = matrix_used_ut_per_a_;
  cage.matrix_used = file.matrix_used;
  cage.time = file.time;
  cage.lab_config = options_.config_path;
  cage.lab_config_hash = text_hash(options_.config_text);
  write_file_atomically((fs::path(options_.run_dir) / runfolder::CageFile::kFileName).string(),
                        runfolder::file_text(cage));

  for (const auto& c : checks) {
    if (c.passed) continue;
    if (s.fail_on_check) {
      throw JobError("earth_field check '" + c.name + "' failed: " + c.detail +
                     " (see earth_field.json; set on_check_failure: warn to go on regardless)");
    }
    log_->warn("earth_field check '{}' failed: {}", c.name, c.detail);
  }
}

}  // namespace helmcal::sequencer

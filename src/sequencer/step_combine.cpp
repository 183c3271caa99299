// combine and calibrate: pure computation on the recorded sweeps, so on resume they simply run
// again. combine.json shows, per method, the offsets A and the residual field left in the data,
// so a user sees which method is better (docs/calibration.md, "Joint fit over orientations").
#include <filesystem>

#include "calibration/calibrate.hpp"
#include "calibration/ellipsoid.hpp"
#include "calibration/vector_calibration.hpp"
#include "calibration/joint_fit.hpp"
#include "common/error.hpp"
#include "common/durable_file.hpp"
#include "runfolder/calibration_file.hpp"
#include "runfolder/combine_file.hpp"
#include "runfolder/dataset_file.hpp"
#include "sequencer/engine.hpp"

namespace helmcal::sequencer {

namespace fs = std::filesystem;
namespace {
calibration::CalibrationOptions to_options(const std::optional<CalibrateStep>& c, double field_ut) {
  calibration::CalibrationOptions o;
  o.field_ut = field_ut;
  if (c) {
    o.solver = c->solver;
    o.learning_rate = c->learning_rate;
    o.max_epochs = c->max_epochs;
    o.max_iterations = c->max_iterations;
    o.seed = c->seed;
    o.huber = c->huber;
    o.huber_k = c->huber_k;
    o.noise_ut = c->noise_ut;
    o.max_cubic = c->max_cubic;
    o.scale_min = c->scale_min;
    o.scale_max = c->scale_max;
  }
  return o;
}

double sweep_field_ut(const Procedure& p) {
  for (const Step& s : p.steps) {
    if (const auto* sw = std::get_if<SweepStep>(&s.body)) return sw->field_ut;
  }
  return 60.0;
}
}  // namespace

void Engine::step_combine(int index, const CombineStep& s) {
  const double field_ut = sweep_field_ut(procedure_);
  // Averages are compared with the solver's defaults for speed (LM), unless the calibrate step
  // that follows says otherwise; its options are what the dataset will be calibrated with anyway.
  const calibration::CalibrationOptions opts = to_options(calibrate_options_after(index), field_ut);

  auto subset = [&](std::initializer_list<Orientation> os) {
    std::vector<calibration::OrientationSweep> out;
    for (Orientation o : os) {
      auto it = sweeps_.find(o);
      if (it == sweeps_.end()) return std::vector<calibration::OrientationSweep>{};
      out.push_back(it->second);
    }
    return out;
  };
  struct Method {
    CombineMethod id;
    std::vector<calibration::OrientationSweep> sweeps;
  };
  std::vector<Method> methods;
  if (auto three = subset({Orientation::initial, Orientation::z180, Orientation::y180}); !three.empty()) {
    methods.push_back({CombineMethod::three_orientation_average, three});
  }
  if (auto four = subset({Orientation::initial, Orientation::z180, Orientation::y180, Orientation::x180});
      !four.empty()) {
    methods.push_back({CombineMethod::four_orientation_average, four});
  }

  runfolder::CombineFile out;
  out.field_ut = field_ut;
  out.used_for_dataset = to_string(s.use);
  std::map<CombineMethod, Vec3> offsets_ut;
  std::map<CombineMethod, Mat3> factors;
  for (const Method& m : methods) {
    const auto combined = calibration::average_orientations(m.sweeps);
    runfolder::CombineMethodRecord entry;
    entry.method = to_string(m.id);
    entry.samples = static_cast<long>(combined.size());
    entry.orientations.emplace();
    for (const auto& sw : m.sweeps) entry.orientations->push_back(sw.orientation);
    entry.residual_factor = calibration::residual_factor(m.sweeps);
    entry.points_left_out = calibration::points_missing_somewhere(m.sweeps);
    factors[m.id] = calibration::residual_factor(m.sweeps);
    try {
      const calibration::CalibrationReport rep = calibration::calibrate(to_samples(combined), opts);
      offsets_ut[m.id] = rep.fit.constants.A * field_ut;
      entry.offsets = rep.fit.constants.A;
      entry.offsets_ut = offsets_ut[m.id];
      entry.offsets_sigma_ut = rep.fit.sigma.A * field_ut;
      entry.after_std_ut = rep.after.std_ut;
      entry.after_pp_ut = rep.after.pp_ut;
    } catch (const std::exception& e) {
      entry.error = e.what();
    }
    out.methods.push_back(entry);
    if (m.id == s.use) {
      dataset_ = combined;
      have_dataset_ = true;
    }
  }
  if (!have_dataset_) throw JobError("combine: the sweeps for " + std::string(to_string(s.use)) + " are missing");

  // The residual field e. The joint fit estimates it directly; failing that, the difference of
  // the three- and four-orientation offsets gives it, since A3 - A4 = -mean(R_3) e / F.
  std::optional<Vec3> residual_ut;
  std::string residual_source;
  if (s.joint_fit && sweeps_.size() >= 2) {
    std::vector<calibration::OrientedSample> samples;
    for (const auto& [o, sw] : sweeps_) {
      for (const auto& p : sw.points) {
        for (const Vec3& r : p.readings_ut) samples.push_back({r, p.target_ut, sw.rotation, p.point});
      }
    }
    runfolder::CombineMethodRecord entry;
    entry.method = "joint_fit";
    entry.samples = static_cast<long>(samples.size());
    try {
      const calibration::JointFitResult jr = calibration::fit_joint(samples, opts);
      entry.offsets = jr.fit.constants.A;
      entry.offsets_ut = jr.fit.constants.A * field_ut;
      entry.offsets_sigma_ut = jr.fit.sigma.A * field_ut;
      entry.residual_field_ut = jr.residual_field_ut;
      entry.residual_sigma_ut = jr.residual_sigma_ut;
      entry.converged = jr.fit.converged;
      residual_ut = jr.residual_field_ut;
      residual_source = "joint_fit";
      log_->info("combine: joint fit residual field ({:.3f}, {:.3f}, {:.3f}) uT", jr.residual_field_ut(0),
                 jr.residual_field_ut(1), jr.residual_field_ut(2));
    } catch (const std::exception& e) {
      entry.error = e.what();
    }
    out.methods.push_back(entry);
  }
  if (!residual_ut && offsets_ut.count(CombineMethod::three_orientation_average) &&
      offsets_ut.count(CombineMethod::four_orientation_average)) {
    const Vec3 d = offsets_ut[CombineMethod::three_orientation_average] - offsets_ut[CombineMethod::four_orientation_average];
    residual_ut = Vec3(3.0 * d(0), -3.0 * d(1), -3.0 * d(2));
    residual_source = "three_minus_four_orientation_offsets";
  }
  if (residual_ut) {
    out.residual_field_ut = *residual_ut;
    out.residual_field_source = residual_source;
    for (auto& entry : out.methods) {
      for (const auto& [id, f] : factors) {
        if (entry.method != to_string(id)) continue;
        // What this average leaves of e in its data, and the bias that puts in its offsets.
        entry.residual_field_ut = f * *residual_ut;
        entry.offset_bias_ut = -(f * *residual_ut);
      }
    }
  }
  write_file_atomically((fs::path(options_.run_dir) / runfolder::CombineFile::kFileName).string(),
                                runfolder::file_text(out));
  runfolder::write_dataset((fs::path(options_.run_dir) / runfolder::DatasetFile::kFileName).string(),
                           to_samples(dataset_));
  log_->info("combine: {} samples in dataset.csv ({})", dataset_.size(), to_string(s.use));
}

// The vector method on the un-averaged sweeps: with two or more orientations the residual field e
// is fitted jointly (calibrate_vector_campaign), with one the dataset's points are fitted as they
// are. A fit that cannot run is logged and left out, the scalar result still stands.
void Engine::add_vector_method(calibration::CalibrationReport& rep,
                               const calibration::CalibrationOptions& opts) {
  std::vector<calibration::OrientedSample> samples;
  for (const auto& [o, sw] : sweeps_)
    for (const auto& p : sw.points)
      for (const Vec3& r : p.readings_ut) samples.push_back({r, p.target_ut, sw.rotation, p.point});
  try {
    rep.vector = sweeps_.size() >= 2 ? calibration::calibrate_vector_campaign(samples, opts)
                                     : calibration::calibrate_vector(to_samples(dataset_), opts);
    const auto& v = *rep.vector;
    log_->info("calibrate (vector): rotation {:.3f} deg, rms {:.3f} uT, heading max {:.3f} deg; verdict {}",
               v.rotation_angle_deg, v.metrics.rms_ut, v.metrics.heading_max_deg,
               v.verdict.accepted ? "accepted" : "REJECTED");
    for (const auto& r : v.verdict.reasons) log_->warn("calibrate (vector): {}", r);
  } catch (const InputError& e) {
    log_->warn("calibrate (vector): not computed: {}", e.what());
  }
}

void Engine::step_calibrate(int index, const CalibrateStep& s) {
  const double field_ut = sweep_field_ut(procedure_);
  if (!have_dataset_) {
    // No combine step: the last sweep as it is, in the sensor frame.
    const calibration::OrientationSweep* last = nullptr;
    for (std::size_t i = 0; i < static_cast<std::size_t>(index); ++i) {
      if (const auto* sw = std::get_if<SweepStep>(&procedure_.steps[i].body)) {
        if (auto it = sweeps_.find(sw->orientation); it != sweeps_.end()) last = &it->second;
      }
    }
    if (!last) throw JobError("calibrate: no sweep data");
    dataset_ = calibration::average_orientations({*last});
    have_dataset_ = true;
    runfolder::write_dataset((fs::path(options_.run_dir) / runfolder::DatasetFile::kFileName).string(),
                           to_samples(dataset_));
  }
  const calibration::CalibrationOptions opts = to_options(s, field_ut);
  calibration::CalibrationReport rep = calibration::calibrate(to_samples(dataset_), opts);
  if (s.method == "vector" || s.method == "all") add_vector_method(rep, opts);
  if (s.method == "all") {
    try {
      rep.ellipsoid = calibration::calibrate_ellipsoid(to_samples(dataset_), opts);
    } catch (const InputError& e) {
      log_->warn("calibrate (ellipsoid): not computed: {}", e.what());
    }
  }
  runfolder::write_calibration_json((fs::path(options_.run_dir) / runfolder::CalibrationFile::kFileName).string(),
                                    rep);
  summary_.calibration = rep;
  log_->info("calibrate ({}): before p-p {:.3f} uT std {:.3f} uT; after p-p {:.3f} uT std {:.3f} uT; noise floor "
             "{:.3f} uT; verdict {}",
             rep.fit.solver, rep.before.pp_ut, rep.before.std_ut, rep.after.pp_ut, rep.after.std_ut,
             rep.noise_floor_ut, rep.verdict.accepted ? "accepted" : "REJECTED");
  for (const auto& r : rep.verdict.reasons) log_->warn("calibrate: {}", r);
}

}  // namespace helmcal::sequencer

#include "sequencer/combine_sweeps.hpp"

#include "calibration/calibrate.hpp"
#include "calibration/joint_fit.hpp"
#include "common/error.hpp"

namespace helmcal::sequencer {

namespace {

// Every sweep of `orientations`, or none when one is missing.
std::vector<calibration::OrientationSweep> sweeps_of(const std::map<Orientation, calibration::OrientationSweep>& sweeps,
                                                     std::initializer_list<Orientation> orientations) {
  std::vector<calibration::OrientationSweep> out;
  for (Orientation o : orientations) {
    auto it = sweeps.find(o);
    if (it == sweeps.end()) return {};
    out.push_back(it->second);
  }
  return out;
}

}  // namespace

std::vector<calibration::OrientedSample> oriented_samples(
    const std::map<Orientation, calibration::OrientationSweep>& sweeps) {
  std::vector<calibration::OrientedSample> samples;
  for (const auto& [o, sw] : sweeps) {
    for (const auto& p : sw.points) {
      for (const Vec3& r : p.readings_ut) samples.push_back({r, p.target_ut, sw.rotation, p.point});
    }
  }
  return samples;
}

CombineOutcome combine_sweeps(const CombineStep& s, const std::map<Orientation, calibration::OrientationSweep>& sweeps,
                              const calibration::CalibrationOptions& opts) {
  const double field_ut = opts.field_ut;
  struct Method {
    CombineMethod id;
    std::vector<calibration::OrientationSweep> sweeps;
  };
  std::vector<Method> methods;
  if (auto three = sweeps_of(sweeps, {Orientation::initial, Orientation::z180, Orientation::y180}); !three.empty()) {
    methods.push_back({CombineMethod::three_orientation_average, three});
  }
  if (auto four = sweeps_of(sweeps, {Orientation::initial, Orientation::z180, Orientation::y180, Orientation::x180});
      !four.empty()) {
    methods.push_back({CombineMethod::four_orientation_average, four});
  }

  CombineOutcome outcome;
  runfolder::CombineFile& out = outcome.file;
  out.field_ut = field_ut;
  out.used_for_dataset = to_string(s.use);
  bool have_dataset = false;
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
      const calibration::CalibrationReport rep = calibration::calibrate(calibration::to_samples(combined), opts);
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
      outcome.dataset = combined;
      have_dataset = true;
    }
  }
  if (!have_dataset) throw JobError("combine: the sweeps for " + std::string(to_string(s.use)) + " are missing");

  // The residual field e. The joint fit estimates it directly; failing that, the difference of
  // the three- and four-orientation offsets gives it, since A3 - A4 = -mean(R_3) e / F.
  std::optional<Vec3> residual_ut;
  std::string residual_source;
  if (s.joint_fit && sweeps.size() >= 2) {
    const std::vector<calibration::OrientedSample> samples = oriented_samples(sweeps);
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
  return outcome;
}

}  // namespace helmcal::sequencer

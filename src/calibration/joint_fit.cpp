#include "calibration/joint_fit.hpp"

#include <cmath>

#include "calibration/closed_form_start.hpp"
#include "calibration/levenberg_marquardt.hpp"
#include "calibration/model_gradient.hpp"
#include "calibration/solvers.hpp"
#include "calibration/uncertainty.hpp"
#include "common/error.hpp"

namespace helmcal::calibration {

namespace {

using JointVector = Eigen::Matrix<double, kJointParameterCount, 1>;

struct Row {
  Vec3 raw;       // normalised reading
  Vec3 applied;   // normalised target
  Eigen::Matrix3d rotation;
};

struct JointResidual {
  const std::vector<Row>* rows;
  void operator()(const JointVector& p, std::size_t i, double& r, JointVector& j) const {
    const Row& row = (*rows)[i];
    const MagnitudeGradient g =
        magnitude_gradient(Constants::from_vector(p.head<kParameterCount>()), row.raw);
    const Vec3 truth = row.applied + row.rotation * p.tail<3>();
    const double truth_norm = truth.norm();
    r = g.magnitude - truth_norm;
    j.head<kParameterCount>() = g.d_params;
    j.tail<3>() = truth_norm > 0.0 ? Vec3(-(row.rotation.transpose() * truth) / truth_norm)
                                   : Vec3::Zero();
  }
};

}  // namespace

JointFitResult fit_joint(const std::vector<OrientedSample>& samples,
                         const CalibrationOptions& options) {
  validate(options);
  JointFitResult out;
  std::vector<Row> rows;
  rows.reserve(samples.size());
  std::vector<Eigen::Matrix3d> rotations;
  for (const OrientedSample& s : samples) {
    if (!s.reading_ut.allFinite() || !s.applied_ut.allFinite() || !s.rotation.allFinite()) {
      ++out.rejected_non_finite;
      continue;
    }
    rows.push_back({s.reading_ut / options.field_ut, s.applied_ut / options.field_ut, s.rotation});
    bool known = false;
    for (const auto& r : rotations) known = known || r.isApprox(s.rotation, 1e-9);
    if (!known) rotations.push_back(s.rotation);
  }
  out.samples_used = static_cast<int>(rows.size());
  if (out.samples_used <= kJointParameterCount)
    throw InputError("the joint fit has " + std::to_string(out.samples_used) +
                     " usable samples; the 15 parameters (12 constants + residual field) need more "
                     "than 15: measure a sweep in each orientation");
  if (rotations.size() < 2)
    throw InputError("the joint fit needs samples from at least two fixture orientations: in one, "
                     "the residual field and the offsets A cannot be told apart");

  // The constants start from the closed-form estimate, as the scalar solvers do: from the
  // identity a hard-iron offset near the field or larger drives this fit, too, to the trivial
  // minimum B -> 0, |A| -> 1 (closed_form_start.hpp), since |b_i + R_i eps| is about 1. The
  // residual field starts at 0: it is the reversed-current estimate's small error, and a scalar
  // closed form on the readings cannot tell it from A anyway.
  std::vector<Vec3> raw;
  raw.reserve(rows.size());
  for (const Row& row : rows) raw.push_back(row.raw);
  const StartEstimate closed_form = closed_form_start(raw);
  JointVector start = JointVector::Zero();
  start.head<kParameterCount>() = closed_form.constants.to_vector();
  LmSettings settings;
  settings.max_iterations = options.max_iterations;
  const JointResidual residual{&rows};
  auto outcome = levenberg_marquardt<kJointParameterCount>(residual, rows.size(), start, nullptr,
                                                           settings);
  std::vector<double> weights;
  int iterations = outcome.iterations;
  if (options.huber) {
    for (int round = 0; round < 20; ++round) {
      std::vector<double> r(rows.size());
      JointVector unused;
      for (std::size_t i = 0; i < rows.size(); ++i) residual(outcome.params, i, r[i], unused);
      std::vector<double> next = huber_weights(r, options.huber_k);
      double change = weights.empty() ? 1.0 : 0.0;
      for (std::size_t i = 0; i < next.size() && !weights.empty(); ++i)
        change = std::max(change, std::abs(next[i] - weights[i]));
      weights = std::move(next);
      if (change <= 1e-6) break;
      outcome = levenberg_marquardt<kJointParameterCount>(residual, rows.size(), outcome.params,
                                                          &weights, settings);
      iterations += outcome.iterations;
    }
  }
  const auto ne = accumulate_normal_equations<kJointParameterCount>(
      residual, rows.size(), outcome.params, weights.empty() ? nullptr : &weights);
  const auto u = uncertainty<kJointParameterCount>(ne.jtj, ne.weighted_ssr, rows.size());

  FitResult& fit = out.fit;
  fit.solver = "lm-joint";
  fit.start = closed_form.constants;
  fit.start_centre = closed_form.centre;
  fit.start_method = closed_form.method;
  fit.iterations = iterations;
  fit.converged = outcome.converged && outcome.params.allFinite();
  fit.stop_reason = outcome.stop_reason;
  fit.history = std::move(outcome.history);
  fit.constants = Constants::from_vector(outcome.params.head<kParameterCount>());
  fit.sigma = Constants::from_vector(u.sigma.head<kParameterCount>());
  fit.covariance = u.covariance.topLeftCorner<kParameterCount, kParameterCount>();
  fit.correlation = u.correlation.topLeftCorner<kParameterCount, kParameterCount>();
  fit.residual_sigma = u.residual_sigma;
  out.residual_field_ut = outcome.params.tail<3>() * options.field_ut;
  out.residual_sigma_ut = u.sigma.tail<3>() * options.field_ut;
  out.correlation = u.correlation;
  return out;
}

}  // namespace helmcal::calibration

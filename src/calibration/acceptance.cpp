#include "calibration/acceptance.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <string>

namespace helmcal::calibration {

namespace {

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace

double smallest_spread(const std::vector<Vec3>& points) {
  if (points.size() < 2) return 0.0;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
}

std::string collapse_problem(const FitResult& fit, const std::vector<Vec3>& corrected,
                             const AcceptanceBounds& b) {
  Vec3 mean_direction = Vec3::Zero();
  std::size_t n = 0;
  for (const Vec3& v : corrected) {
    const double norm = v.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) continue;
    mean_direction += v / norm;
    ++n;
  }
  const double resultant = n > 0 ? mean_direction.norm() / static_cast<double>(n) : 1.0;
  const double start_scale = fit.start_method.empty() ? 0.0 : fit.start.B.minCoeff();
  const double scale_ratio = start_scale > 0.0 ? fit.constants.B.minCoeff() / start_scale : 1.0;
  if (resultant <= b.collapse_resultant_max && scale_ratio >= b.collapse_scale_ratio_min) return {};
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "the fit reached the trivial solution, refused: the corrected directions have a "
                "mean resultant of %.3f (a sphere gives 0, one repeated vector 1; limit %.2f) and "
                "the smallest scale is %.3f of the closed-form start's (limit %.2f). Check "
                "--field-ut and that the data cover the sphere",
                resultant, b.collapse_resultant_max, scale_ratio, b.collapse_scale_ratio_min);
  return buf;
}

Verdict judge(const FitResult& fit, const std::vector<Vec3>& corrected, double residual_to_floor,
              const AcceptanceBounds& b) {
  Verdict v;
  auto& r = v.reasons;
  const ParameterVector p = fit.constants.to_vector();
  if (!p.allFinite()) {
    r.push_back("the fit diverged: constants are not finite (" + fit.stop_reason + ")");
    return v;
  }
  if (!fit.converged) r.push_back("the solver did not converge: " + fit.stop_reason);
  if (!fit.sigma.to_vector().allFinite())
    r.push_back("the constants' uncertainty is not finite: the data do not determine all 12 "
                "constants (cover the whole sphere)");
  // Reasons by cause: a collapsed fit (the cause) before the bounds its constants then break.
  if (const std::string collapse = collapse_problem(fit, corrected, b); !collapse.empty())
    r.push_back(collapse);
  const double spread = smallest_spread(corrected);
  if (spread < b.spread_min)
    r.push_back(fmt("corrected points span only %.3f (need %.2f) in their narrowest direction: "
                    "the fit collapsed the data to a patch, or the points do not cover the sphere",
                    spread, b.spread_min));
  static const char* axes = "xyz";
  for (int i = 0; i < 3; ++i) {
    const double scale = fit.constants.B(i);
    if (scale < b.scale_min || scale > b.scale_max) {
      r.push_back(std::string("scale B") + axes[i] +
                 fmt(" = %.4f is outside [%.2f, %.2f]: check the sensor gain setting and --field-ut",
                     scale, b.scale_min, b.scale_max));
    }
    if (std::abs(fit.constants.C(i)) > b.cubic_abs_max)
      r.push_back(std::string("cubic C") + axes[i] +
                  fmt(" = %.4f exceeds +-%.3f: the sensor saturates or the field is not the same "
                      "magnitude at every point",
                      fit.constants.C(i), b.cubic_abs_max));
    if (std::abs(fit.constants.A(i)) > b.offset_abs_max)
      r.push_back(std::string("offset A") + axes[i] +
                  fmt(" = %.4f exceeds +-%.2f of the field: the sensor spends most of its range on its "
                      "own offset, or --field-ut is wrong; remove the magnetised part",
                      fit.constants.A(i), b.offset_abs_max));
  }
  const std::pair<const char*, double> orth[] = {
      {"Oyx", fit.constants.O_yx}, {"Ozy", fit.constants.O_zy}, {"Ozx", fit.constants.O_zx}};
  for (const auto& [name, value] : orth)
    if (std::abs(value) > b.orthogonality_abs_max)
      r.push_back(std::string("orthogonality ") + name +
                  fmt(" = %.4f exceeds +-%.2f (11 deg): check the sensor mounting and axis order",
                      value, b.orthogonality_abs_max));
  if (!(residual_to_floor <= b.residual_to_floor_max))
    r.push_back(fmt("calibrated std is %.2f times the noise floor (limit %.1f): the field was not "
                    "steady, the data have outliers (try --huber) or the coil constants are wrong",
                    residual_to_floor, b.residual_to_floor_max));
  v.accepted = r.empty();
  return v;
}

RunVerdict judge_run(const std::optional<Verdict>& fit, const std::string& run_outcome,
                     const std::string& run_reason, const std::vector<Check>& field_checks) {
  RunVerdict out;
  if (fit) {
    out.level = fit->accepted ? RunVerdictLevel::accepted : RunVerdictLevel::rejected;
    out.title = fit->accepted ? "ACCEPTED: calibration within bounds" : "REJECTED: do not fly these constants";
    out.reasons = fit->reasons;
  } else {
    out.level = RunVerdictLevel::no_calibration;
    out.title = "NO CALIBRATION in this folder";
    out.reasons.push_back("calibration.json is missing or unreadable");
  }
  if (!run_outcome.empty() && run_outcome != "done") {
    if (out.level == RunVerdictLevel::accepted) {
      out.level = RunVerdictLevel::warning;
      out.title = "ACCEPTED fit, but the run " + run_outcome;
    } else if (out.level == RunVerdictLevel::no_calibration) {
      out.level = RunVerdictLevel::rejected;
      out.title = "RUN " + run_outcome + ": no calibration";
    }
    out.reasons.push_back("run " + run_outcome + (run_reason.empty() ? "" : ": " + run_reason));
  }
  for (const Check& check : field_checks) {
    if (check.passed) continue;
    if (out.level == RunVerdictLevel::accepted) {
      out.level = RunVerdictLevel::warning;
      out.title = "ACCEPTED fit, but a field check failed";
    }
    out.reasons.push_back("check " + check.name + " failed" + (check.detail.empty() ? "" : ": " + check.detail));
  }
  return out;
}

}  // namespace helmcal::calibration

#include "calibration/vector_calibration.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "calibration/acceptance.hpp"
#include "calibration/calibrate.hpp"
#include "calibration/cross_validation.hpp"
#include "calibration/heading.hpp"
#include "calibration/model_gradient.hpp"
#include "calibration/noise_choice.hpp"
#include "calibration/preprocess.hpp"
#include "calibration/rotation.hpp"
#include "calibration/vector_fit.hpp"
#include "common/error.hpp"

namespace helmcal::calibration {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double vector_floor_ut(const Constants& k, const std::vector<VectorPoint>& points,
                       const std::vector<int>& samples_per_point, double noise_ut, int parameters) {
  const double n3 = 3.0 * static_cast<double>(points.size());
  if (n3 <= parameters) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    sum += model_jacobian_raw(k, points[i].raw).squaredNorm() /
           std::max(1, i < samples_per_point.size() ? samples_per_point[i] : 1);
  return noise_ut * std::sqrt(sum / static_cast<double>(points.size()) * (n3 - parameters) / n3);
}

VectorReport finish(const VectorFit& fit, const std::vector<VectorPoint>& points,
                    const std::vector<int>& samples_per_point, double noise_ut,
                    const CalibrationOptions& options) {
  const double field_ut = options.field_ut;
  VectorReport out;
  out.fit = fit.fit;
  out.rotation = fit.rotation;
  const Vec3 w = rotation_log(fit.rotation);
  out.rotation_angle_deg = w.norm() * kDeg;
  out.rotation_axis = w.norm() > 0.0 ? Vec3(w.normalized()) : Vec3::Zero();
  out.rotation_sigma_deg = fit.rotation_sigma_rad * kDeg;
  out.rotation_covariance_rad2 = fit.rotation_covariance_rad2;
  if (fit.residual_field) {
    out.residual_field_ut = *fit.residual_field * field_ut;
    out.residual_field_sigma_ut = *fit.residual_field_sigma * field_ut;
  }
  const Vec3 e = fit.residual_field.value_or(Vec3::Zero());
  std::vector<Vec3> corrected, applied;
  corrected.reserve(points.size());
  applied.reserve(points.size());
  for (const VectorPoint& p : points) {
    corrected.push_back(apply_vector(fit.fit.constants, fit.rotation, p.raw));
    applied.push_back(p.applied + p.orientation * e);
  }
  out.metrics = vector_metrics(corrected, applied, field_ut);
  const int parameters = kParameterCount + 3 + (fit.residual_field ? 3 : 0);
  out.noise_floor_ut =
      vector_floor_ut(fit.fit.constants, points, samples_per_point, noise_ut, parameters);
  // The bounds on the constants are the scalar fit's; the residual is judged as an rms vector
  // error against its own floor (the scalar check is skipped by passing 0).
  AcceptanceBounds bounds;
  bounds.cubic_abs_max = options.max_cubic;
  bounds.scale_min = options.scale_min;
  bounds.scale_max = options.scale_max;
  out.verdict = judge(fit.fit, corrected, 0.0, bounds);
  if (!fit.rotation_sigma_rad.allFinite())
    out.verdict.reasons.push_back(
        "the rotation's uncertainty is not finite: the applied fields do not span three "
        "directions; sweep the whole sphere");
  const double ratio = out.noise_floor_ut > 0.0 ? out.metrics.rms_ut / out.noise_floor_ut
                                                : std::numeric_limits<double>::infinity();
  if (!(ratio <= 3.0))
    out.verdict.reasons.push_back(fmt::format(
        "the rms vector error {:.3f} uT is {:.2f} times its noise floor {:.3f} uT (limit 3): the "
        "applied field columns bx,by,bz do not describe what the sensor saw; check that they are "
        "in the fixture frame, in uT, and that the coil constants are right",
        out.metrics.rms_ut, ratio, out.noise_floor_ut));
  out.verdict.accepted = out.verdict.reasons.empty();
  return out;
}

void add_cross_validation(VectorReport& out, const std::vector<VectorPoint>& points,
                          const VectorFitSettings& settings, double field_ut) {
  // A flagged fit is a warning the CLI prints, not a rejection (docs/calibration.md).
  out.cross_validation = cross_validate_vector(points, settings, field_ut);
}

}  // namespace

VectorMetrics vector_metrics(const std::vector<Vec3>& corrected, const std::vector<Vec3>& applied,
                             double field_ut) {
  VectorMetrics m;
  double sq = 0.0;
  for (std::size_t i = 0; i < corrected.size() && i < applied.size(); ++i) {
    const double err = (corrected[i] - applied[i]).norm() * field_ut;
    sq += err * err;
    m.max_ut = std::max(m.max_ut, err);
  }
  if (!corrected.empty()) m.rms_ut = std::sqrt(sq / static_cast<double>(corrected.size()));
  if (const auto h = heading_error(corrected, applied)) {
    m.heading_rms_deg = h->rms_deg;
    m.heading_max_deg = h->max_deg;
  } else {
    m.heading_rms_deg = m.heading_max_deg = std::numeric_limits<double>::quiet_NaN();
  }
  return m;
}

VectorReport calibrate_vector(const std::vector<Sample>& samples, const CalibrationOptions& options) {
  validate(options);
  int missing = 0;
  for (const Sample& s : samples) missing += s.applied_ut ? 0 : 1;
  if (missing > 0)
    throw InputError(fmt::format(
        "the vector method needs the applied field on every row: {} of {} rows lack it; add the "
        "columns bx,by,bz (applied field in the fixture frame, uT), or use --method scalar",
        missing, samples.size()));
  const PreparedData data = prepare(samples, options.field_ut, options.seed);
  const int points = static_cast<int>(data.raw.size());
  if (points < kMinimumPoints)
    throw InputError(fmt::format(
        "{} distinct usable points, fewer than the {} the vector fit needs; measure more field "
        "directions over the sphere (the paper uses 200)",
        points, kMinimumPoints));
  std::vector<VectorPoint> vp;
  vp.reserve(data.raw.size());
  for (std::size_t i = 0; i < data.raw.size(); ++i) vp.push_back({data.raw[i], *data.applied[i]});
  VectorFitSettings settings;
  settings.max_iterations = options.max_iterations;
  const VectorFit fit = fit_vector(vp, settings);
  VectorReport out =
      finish(fit, vp, data.samples_per_point, choose_noise(options, data).sigma_ut, options);
  add_cross_validation(out, vp, settings, options.field_ut);
  return out;
}

VectorReport calibrate_vector_campaign(const std::vector<OrientedSample>& samples,
                                       const CalibrationOptions& options) {
  validate(options);
  std::vector<VectorPoint> vp;
  std::vector<Eigen::Matrix3d> orientations;
  for (const OrientedSample& s : samples) {
    if (!s.reading_ut.allFinite() || !s.applied_ut.allFinite() || !s.rotation.allFinite()) continue;
    vp.push_back({s.reading_ut / options.field_ut, s.applied_ut / options.field_ut, s.rotation});
    bool known = false;
    for (const auto& o : orientations) known = known || o.isApprox(s.rotation, 1e-9);
    if (!known) orientations.push_back(s.rotation);
  }
  if (static_cast<int>(vp.size()) < kMinimumPoints)
    throw InputError(fmt::format(
        "the vector campaign fit has {} usable samples, fewer than {}: measure a sweep in each "
        "orientation", vp.size(), kMinimumPoints));
  if (orientations.size() < 2)
    throw InputError("the vector campaign fit needs samples from at least two fixture orientations: "
                     "in one, the residual field and the offsets A cannot be told apart");
  VectorFitSettings settings;
  settings.max_iterations = options.max_iterations;
  settings.fit_residual_field = true;
  const VectorFit fit = fit_vector(vp, settings);
  const NoiseChoice noise = choose_noise(options, PreparedData{});
  VectorReport out = finish(fit, vp, std::vector<int>(vp.size(), 1), noise.sigma_ut, options);
  add_cross_validation(out, vp, settings, options.field_ut);
  return out;
}

}  // namespace helmcal::calibration

#include "report/method_points.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "calibration/ellipsoid.hpp"
#include "calibration/heading.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/vector_fit.hpp"

namespace helmcal::report {
namespace {

using calibration::Vec3;
constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

double heading_error_deg(const Vec3& corrected, const Vec3& applied) {
  return calibration::heading_difference_deg(calibration::heading_deg(corrected),
                                             calibration::heading_deg(applied));
}

}  // namespace

std::vector<MethodPoint> compute_method_points(const calibration::CalibrationReport& c,
                                               const std::vector<PointSample>& samples,
                                               const Vec3& residual_left_ut) {
  const double f = c.field_ut;
  std::optional<calibration::EllipsoidFit> ellipsoid;
  if (c.ellipsoid) {
    ellipsoid.emplace();
    ellipsoid->offset = c.ellipsoid->offset_ut / f;
    ellipsoid->matrix = c.ellipsoid->matrix;
    ellipsoid->ok = true;
  }
  std::vector<MethodPoint> out;
  out.reserve(samples.size());
  for (const PointSample& s : samples) {
    if (!s.applied_ut || !(s.applied_ut->norm() > 0.0)) continue;
    const Vec3& b = *s.applied_ut;
    const Vec3 raw = s.raw_ut / f;
    MethodPoint p;
    p.lon_deg = std::atan2(b.y(), b.x()) * kDegreesPerRadian;
    p.lat_deg = std::asin(std::clamp(b.z() / b.norm(), -1.0, 1.0)) * kDegreesPerRadian;
    const bool heading = calibration::has_heading(b);
    if (heading) {
      const double h = calibration::heading_deg(b);
      p.heading_deg = h < 0.0 ? h + 360.0 : h;
      p.scalar_heading_error_deg = heading_error_deg(calibration::correct(c.fit.constants, raw), b);
    }
    if (c.vector) {
      const Vec3 corrected_ut =
          calibration::apply_vector(c.vector->fit.constants, c.vector->rotation, raw) * f;
      const Vec3 seen_ut = b + residual_left_ut;
      p.vector_residual_ut = (corrected_ut - seen_ut).norm();
      if (heading) p.vector_heading_error_deg = heading_error_deg(corrected_ut, seen_ut);
    }
    if (ellipsoid && heading)
      p.ellipsoid_heading_error_deg = heading_error_deg(calibration::apply_ellipsoid(*ellipsoid, raw), b);
    out.push_back(p);
  }
  return out;
}

std::optional<ErrorSummary> summarise(const std::vector<double>& values) {
  ErrorSummary s;
  double sq = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    ++s.count;
    sq += v * v;
    s.worst = std::max(s.worst, std::abs(v));
  }
  if (s.count == 0) return std::nullopt;
  s.rms = std::sqrt(sq / s.count);
  return s;
}

}  // namespace helmcal::report

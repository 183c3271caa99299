#include "report/point_errors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "calibration/heading.hpp"
#include "calibration/inverse_model.hpp"

namespace helmcal::report {
namespace {

using calibration::Vec3;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

double azimuth_deg(const Vec3& v) { return std::atan2(v.y(), v.x()) * kDegPerRad; }

}  // namespace

std::vector<PointError> compute_point_errors(const calibration::Constants& constants,
                                             double field_ut,
                                             const std::vector<PointSample>& samples) {
  // The hard-iron part alone, as calibration/heading.hpp defines "offsets only": the raw reading
  // the full model maps to zero field is subtracted.
  const Vec3 raw_zero = calibration::distort(constants, Vec3::Zero());

  std::vector<PointError> out;
  out.reserve(samples.size());
  for (const PointSample& s : samples) {
    const Vec3 raw = s.raw_ut / field_ut;
    const Vec3 corrected = calibration::correct(constants, raw);
    PointError e;
    e.before_ut = (raw.norm() - 1.0) * field_ut;
    e.after_ut = (corrected.norm() - 1.0) * field_ut;
    const Vec3 where = s.applied_ut ? *s.applied_ut : corrected;
    const double n = where.norm();
    e.lon_deg = azimuth_deg(where);
    e.lat_deg = n > 0.0 ? std::asin(std::clamp(where.z() / n, -1.0, 1.0)) * kDegPerRad : 0.0;
    if (s.applied_ut && std::abs(e.lat_deg) <= kHeadingMaxElevationDeg) {
      using calibration::heading_deg;
      using calibration::heading_difference_deg;
      const double truth = heading_deg(*s.applied_ut);
      PointHeading h;
      h.heading_deg = truth < 0.0 ? truth + 360.0 : truth;
      h.raw_error_deg = heading_difference_deg(heading_deg(raw), truth);
      h.offsets_error_deg = heading_difference_deg(heading_deg(raw - raw_zero), truth);
      h.all_error_deg = heading_difference_deg(heading_deg(corrected), truth);
      e.heading = h;
    }
    out.push_back(e);
  }
  return out;
}

std::optional<HeadingWorstCase> heading_worst_case(const std::vector<PointError>& points) {
  HeadingWorstCase w;
  for (const PointError& p : points) {
    if (!p.heading) continue;
    ++w.points;
    w.raw_deg = std::max(w.raw_deg, std::abs(p.heading->raw_error_deg));
    w.offsets_deg = std::max(w.offsets_deg, std::abs(p.heading->offsets_error_deg));
    w.all_deg = std::max(w.all_deg, std::abs(p.heading->all_error_deg));
  }
  if (w.points == 0) return std::nullopt;
  return w;
}

}  // namespace helmcal::report

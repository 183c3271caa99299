#include "orbit/earth_frames.hpp"
#include "orbit/angles.hpp"

#include <cmath>
#include <numbers>

namespace helmcal::orbit {
namespace {

constexpr double kE2 = kWgs84Flattening * (2.0 - kWgs84Flattening);  // first eccentricity squared

}  // namespace

Eigen::Vector3d teme_to_ecef(const Eigen::Vector3d& teme, double gmst_rad) {
  const double c = std::cos(gmst_rad), s = std::sin(gmst_rad);
  return {c * teme.x() + s * teme.y(), -s * teme.x() + c * teme.y(), teme.z()};
}

Eigen::Vector3d ecef_to_teme(const Eigen::Vector3d& ecef, double gmst_rad) {
  const double c = std::cos(gmst_rad), s = std::sin(gmst_rad);
  return {c * ecef.x() - s * ecef.y(), s * ecef.x() + c * ecef.y(), ecef.z()};
}

Geodetic ecef_to_geodetic(const Eigen::Vector3d& r) {
  const double a = kWgs84SemiMajorKm;
  const double b = a * (1.0 - kWgs84Flattening);
  const double ep2 = (a * a - b * b) / (b * b);
  const double p = std::hypot(r.x(), r.y());
  // Bowring (1976): start from the parametric latitude and refine; three passes reach 1e-12 rad.
  double beta = std::atan2(r.z() * a, p * b);
  double lat = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double sb = std::sin(beta), cb = std::cos(beta);
    lat = std::atan2(r.z() + ep2 * b * sb * sb * sb, p - kE2 * a * cb * cb * cb);
    beta = std::atan2((1.0 - kWgs84Flattening) * std::sin(lat), std::cos(lat));
  }
  const double sl = std::sin(lat);
  const double n = a / std::sqrt(1.0 - kE2 * sl * sl);
  // Away from the poles the horizontal form is the better conditioned one, near them the vertical.
  const double alt = std::fabs(std::cos(lat)) > 1e-3 ? p / std::cos(lat) - n
                                                     : r.z() / sl - n * (1.0 - kE2);
  return {lat / kDegToRad, std::atan2(r.y(), r.x()) / kDegToRad, alt};
}

Eigen::Vector3d geodetic_to_ecef(const Geodetic& g) {
  const double lat = g.latitude_deg * kDegToRad, lon = g.longitude_deg * kDegToRad;
  const double sl = std::sin(lat);
  const double n = kWgs84SemiMajorKm / std::sqrt(1.0 - kE2 * sl * sl);
  return {(n + g.altitude_km) * std::cos(lat) * std::cos(lon),
          (n + g.altitude_km) * std::cos(lat) * std::sin(lon), (n * (1.0 - kE2) + g.altitude_km) * sl};
}

Eigen::Matrix3d ned_axes_in_ecef(const Geodetic& g) {
  const double lat = g.latitude_deg * kDegToRad, lon = g.longitude_deg * kDegToRad;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  Eigen::Matrix3d axes;
  axes.col(0) << -sl * co, -sl * so, cl;   // north
  axes.col(1) << -so, co, 0.0;             // east
  axes.col(2) << -cl * co, -cl * so, -sl;  // down
  return axes;
}

}  // namespace helmcal::orbit

#include "orbit/kepler.hpp"
#include "orbit/angles.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "orbit/earth_frames.hpp"

namespace helmcal::orbit {
namespace {

constexpr double kMuWgs84Km3PerS2 = 398600.4418;  // WGS-84 / EGM96 GM of the Earth

}  // namespace

KeplerOrbit::KeplerOrbit(const KeplerElements& e) : elements_(e) {
  if (!(e.eccentricity >= 0.0 && e.eccentricity < 1.0)) {
    throw InputError(fmt::format("--kepler: the eccentricity {} must be within [0, 1)", e.eccentricity));
  }
  const double perigee_km = e.semi_major_axis_km * (1.0 - e.eccentricity);
  if (!(perigee_km > kWgs84SemiMajorKm)) {
    throw InputError(fmt::format("--kepler: the perigee radius {:.1f} km is inside the Earth ({} km); "
                                 "give the semi-major axis in km from the Earth's centre",
                                 perigee_km, kWgs84SemiMajorKm));
  }
  if (!(e.inclination_deg >= 0.0 && e.inclination_deg <= 180.0)) {
    throw InputError(fmt::format("--kepler: the inclination {} deg must be within 0-180", e.inclination_deg));
  }
  mean_motion_rad_s_ = std::sqrt(kMuWgs84Km3PerS2 / std::pow(e.semi_major_axis_km, 3));
}

TemeState KeplerOrbit::propagate_seconds(double t) const {
  const KeplerElements& k = elements_;
  const double e = k.eccentricity;
  const double mean = std::remainder(k.mean_anomaly_deg * kDegToRad + mean_motion_rad_s_ * t,
                                     2.0 * std::numbers::pi);
  // Newton on E - e sin E = M, from E = M (e < 1 converges from there for all M).
  double ecc_anomaly = e > 0.8 ? std::numbers::pi * (mean < 0 ? -1 : 1) : mean;
  for (int i = 0; i < 30; ++i) {
    const double step = (ecc_anomaly - e * std::sin(ecc_anomaly) - mean) / (1.0 - e * std::cos(ecc_anomaly));
    ecc_anomaly -= step;
    if (std::fabs(step) < 1e-14) break;
  }
  const double a = k.semi_major_axis_km;
  const double b = a * std::sqrt(1.0 - e * e);
  const double ce = std::cos(ecc_anomaly), se = std::sin(ecc_anomaly);
  const double r = a * (1.0 - e * ce);
  const double edot = mean_motion_rad_s_ * a / r;
  const Eigen::Vector3d pos_pf(a * (ce - e), b * se, 0.0);
  const Eigen::Vector3d vel_pf(-a * se * edot, b * ce * edot, 0.0);
  const Eigen::Matrix3d to_inertial =
      (Eigen::AngleAxisd(k.raan_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(k.inclination_deg * kDegToRad, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(k.arg_perigee_deg * kDegToRad, Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  return {to_inertial * pos_pf, to_inertial * vel_pf};
}

}  // namespace helmcal::orbit

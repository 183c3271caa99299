#pragma once
// The frames between an orbit and the field model: TEME (SGP4's true-equator, mean-equinox
// inertial frame), the Earth-fixed frame (TEME turned by GMST; polar motion, < 15 m, is
// neglected), WGS-84 geodetic coordinates and the local north-east-down frame.
#include <Eigen/Core>

#include "orbit/utc_time.hpp"

namespace helmcal::orbit {

// WGS-84 (NIMA TR8350.2, table 3.1): semi-major axis and flattening.
inline constexpr double kWgs84SemiMajorKm = 6378.137;
inline constexpr double kWgs84Flattening = 1.0 / 298.257223563;

struct Geodetic {
  double latitude_deg = 0.0;   // geodetic, WGS-84
  double longitude_deg = 0.0;  // east, (-180, 180]
  double altitude_km = 0.0;    // above the ellipsoid
};

// Earth-fixed = R3(gmst) * TEME.
Eigen::Vector3d teme_to_ecef(const Eigen::Vector3d& teme, double gmst_rad);
Eigen::Vector3d ecef_to_teme(const Eigen::Vector3d& ecef, double gmst_rad);

// Bowring's iteration, converged to well below a millimetre at orbital altitudes.
Geodetic ecef_to_geodetic(const Eigen::Vector3d& ecef_km);
Eigen::Vector3d geodetic_to_ecef(const Geodetic& g);

// Columns: the north, east and down unit vectors at `g`, in Earth-fixed axes.
Eigen::Matrix3d ned_axes_in_ecef(const Geodetic& g);

}  // namespace helmcal::orbit

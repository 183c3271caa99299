#pragma once
// Per-point errors of a training set, recomputed from the raw vectors and the constants, for the
// error maps (paper Figs. 3 and 4), the residual histogram and the heading figure.
#include <optional>
#include <vector>

#include "calibration/constants.hpp"

namespace helmcal::report {

struct PointSample {
  calibration::Vec3 raw_ut;                     // sensor reading, sensor frame, uT
  std::optional<calibration::Vec3> applied_ut;  // applied field, sensor frame, uT (when known)
};

// Heading and heading error per point, exactly as calibration/heading.hpp defines them (azimuth
// atan2(y, x) in the sensor frame; "offsets only" subtracts distort(k, 0)). Only points whose
// applied field lies within 60 deg of the x-y plane get one: near the poles the azimuth is undefined.
inline constexpr double kHeadingMaxElevationDeg = 60.0;

struct PointHeading {
  double heading_deg = 0.0;       // of the applied field
  double raw_error_deg = 0.0;     // raw reading
  double offsets_error_deg = 0.0; // only the hard-iron offset removed
  double all_error_deg = 0.0;     // the whole inverse model applied
};

struct PointError {
  double lon_deg = 0.0;   // azimuth of the point on the sphere, atan2(y, x), (-180, 180]
  double lat_deg = 0.0;   // elevation, asin(z / |v|), [-90, 90]
  double before_ut = 0.0; // |raw| - F
  double after_ut = 0.0;  // (|correct(raw / F)| - 1) * F
  std::optional<PointHeading> heading;
};

// The point sits where the applied field points when that is known, else where the corrected
// vector points (the best estimate of the field direction).
std::vector<PointError> compute_point_errors(const calibration::Constants& constants,
                                             double field_ut,
                                             const std::vector<PointSample>& samples);

// Worst case |heading error| over the points that have one, for raw / offsets only / all.
struct HeadingWorstCase {
  int points = 0;
  double raw_deg = 0.0;
  double offsets_deg = 0.0;
  double all_deg = 0.0;
};
std::optional<HeadingWorstCase> heading_worst_case(const std::vector<PointError>& points);

}  // namespace helmcal::report

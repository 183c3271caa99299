#pragma once
// The inverse model of eq. (2.1) and its inverse, the forward sensor model.
#include "calibration/constants.hpp"

namespace helmcal::calibration {

// Applies eq. (2.1): raw normalised sensor output -> corrected normalised field.
Vec3 correct(const Constants& k, const Vec3& raw);

// The forward sensor model: the raw output whose correction is `field`, i.e. correct(k, distort(k,
// field)) == field. Solved axis by axis (x, then y, then z: the model is lower-triangular) by
// Newton on each cubic. Used by the simulator and the tests. Requires B > 0 and C >= 0 per axis
// (monotonic cubics), as every physical sensor has.
Vec3 distort(const Constants& k, const Vec3& field);

}  // namespace helmcal::calibration

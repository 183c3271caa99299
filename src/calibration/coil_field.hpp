#pragma once
// The field of a Helmholtz cage away from its centre, from Biot-Savart. A calibration compares
// the sensor with the field the coils make at the coil centre; a sensor mounted elsewhere (on a
// boom, on the far side of the satellite) sees a slightly different field. These functions give
// that difference, for the simulator's truth and for the report's error budget.
//
// Frames: the coil frame, metres from the cage centre. Pair j's coils are perpendicular to axis j
// at +-spacing/2 along it; a square pair's sides run along the other two axes. Each pair carries
// the same current in both coils, in the sense that makes +axis j field at the centre.
#include <Eigen/Core>

#include "common/coil_geometry.hpp"

namespace helmcal::calibration {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// The field (uT) of one coil pair per ampere-turn (one turn in each coil carrying 1 A) at a point.
// The round loop uses the exact off-axis field (complete elliptic integrals), the square loop the
// closed form of four straight segments. A point on a winding has no finite field: not checked.
Vec3 pair_field_ut_per_ampere_turn(const CoilAxisGeometry& pair, int axis, const Vec3& position_m);

// Column j: pair j's field at the point divided by the size of its field at the centre. The
// identity at the centre.
Mat3 coil_shape_matrix(const CoilGeometry& geometry, const Vec3& position_m);

// The coil matrix at a point: K(p) = S(p) K_centre. The field the currents make at the centre,
// K_centre I, is split into the three pairs' ideal centre fields, and each part takes its pair's
// shape at p. At p = 0 this is K_centre exactly; with a diagonal K_centre column j is pair j's
// Biot-Savart field scaled to K_centre(j, j) at the centre.
Mat3 coil_matrix_at(const CoilGeometry& geometry, const Mat3& k_centre_ut_per_a, const Vec3& position_m);

// How far the coils' field at the point departs from the field commanded at the centre, in parts
// per million of the field: max over unit fields u of |K(p) K(0)^-1 u - u|, the largest singular
// value of S(p) - I. What the report states as the position's error budget.
double field_departure_ppm(const CoilGeometry& geometry, const Vec3& position_m);

}  // namespace helmcal::calibration

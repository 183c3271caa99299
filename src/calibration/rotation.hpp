#pragma once
// Rotations as the vector fit parametrises them: a rotation vector w (axis times angle, radians)
// applied on the left of a fixed start, R = exp([w]x) R0. The left Jacobian J_l(w) maps a small
// change of w to the small rotation it causes in the fixed (fixture) frame:
//   exp([w + dw]x) ~ exp([J_l(w) dw]x) exp([w]x).
// (Standard SO(3) results, e.g. Sola, Deray & Atchuthan, "A micro Lie theory for state
// estimation in robotics", arXiv:1812.01537, eqs. 143-146.)
#include <Eigen/Core>

#include "calibration/constants.hpp"

namespace helmcal::calibration {

// [v]x, the matrix with [v]x u = v x u.
Eigen::Matrix3d skew(const Vec3& v);

// Rodrigues' formula; exact for every angle, the series near zero.
Eigen::Matrix3d rotation_exp(const Vec3& w);

// The rotation vector of a rotation matrix (angle in [0, pi]).
Vec3 rotation_log(const Eigen::Matrix3d& r);

// J_l(w) = I + (1 - cos t)/t^2 [w]x + (t - sin t)/t^3 [w]x^2, t = |w|.
Eigen::Matrix3d left_jacobian(const Vec3& w);

// The rotation nearest to m in the Frobenius norm (SVD, with det = +1).
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m);

}  // namespace helmcal::calibration

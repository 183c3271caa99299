#pragma once
// The scalar output of the inverse model, T = |correct(raw)|, with its analytic derivatives:
// with respect to the 12 constants (what both solvers need) and with respect to the raw reading
// (how much sensor noise the model passes on: the gain in the noise floor).
#include <Eigen/Core>
#include <cmath>

#include "calibration/constants.hpp"

namespace helmcal::calibration {

struct MagnitudeGradient {
  double magnitude = 0.0;   // T
  Vec3 corrected;           // correct(raw)
  ParameterVector d_params; // dT/dk in parameter order Cx..Ozx
};

// Inline: it is the inner loop of every solver.
inline MagnitudeGradient magnitude_gradient(const Constants& k, const Vec3& raw) {
  const double x = raw.x(), y = raw.y(), z = raw.z();
  const double x3 = x * x * x, y3 = y * y * y, z3 = z * z * z;
  MagnitudeGradient g;
  g.corrected = Vec3(k.C.x() * x3 + k.B.x() * x + k.A.x(),
                     k.C.y() * y3 + k.B.y() * y + k.A.y() + k.O_yx * x,
                     k.C.z() * z3 + k.B.z() * z + k.A.z() + k.O_zy * y + k.O_zx * x);
  g.magnitude = g.corrected.norm();
  const double inv = g.magnitude > 0.0 ? 1.0 / g.magnitude : 0.0;
  const double ux = g.corrected.x() * inv, uy = g.corrected.y() * inv, uz = g.corrected.z() * inv;
  g.d_params << ux * x3, uy * y3, uz * z3, ux * x, uy * y, uz * z, ux, uy, uz, uy * x, uz * y, uz * x;
  return g;
}

// d correct / d raw: lower-triangular, as the model is.
inline Eigen::Matrix3d model_jacobian_raw(const Constants& k, const Vec3& raw) {
  Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
  j(0, 0) = 3.0 * k.C.x() * raw.x() * raw.x() + k.B.x();
  j(1, 0) = k.O_yx;
  j(1, 1) = 3.0 * k.C.y() * raw.y() * raw.y() + k.B.y();
  j(2, 0) = k.O_zx;
  j(2, 1) = k.O_zy;
  j(2, 2) = 3.0 * k.C.z() * raw.z() * raw.z() + k.B.z();
  return j;
}

// The gain of the scalar residual to isotropic raw noise at this reading: |J^T u|, u the unit
// corrected field. The residual's noise std is this times the per-axis raw noise.
inline double scalar_noise_gain(const Constants& k, const Vec3& raw) {
  const Vec3 v = magnitude_gradient(k, raw).corrected;
  const double n = v.norm();
  if (!(n > 0.0)) return 1.0;
  return (model_jacobian_raw(k, raw).transpose() * (v / n)).norm();
}

}  // namespace helmcal::calibration

#include "calibration/rotation.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace helmcal::calibration {

Eigen::Matrix3d skew(const Vec3& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

Eigen::Matrix3d rotation_exp(const Vec3& w) {
  const double t = w.norm();
  const Eigen::Matrix3d k = skew(w);
  // Below 1e-6 rad the series' next terms are below 1e-18: rounding, not approximation.
  const double a = t < 1e-6 ? 1.0 - t * t / 6.0 : std::sin(t) / t;
  const double b = t < 1e-6 ? 0.5 - t * t / 24.0 : (1.0 - std::cos(t)) / (t * t);
  return Eigen::Matrix3d::Identity() + a * k + b * k * k;
}

Vec3 rotation_log(const Eigen::Matrix3d& r) {
  const double c = std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0);
  const double t = std::acos(c);
  const Vec3 v(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  if (t < 1e-6) return 0.5 * v;
  if (std::numbers::pi - t < 1e-6) {
    // Near pi the antisymmetric part vanishes: take the axis from the symmetric part.
    const Eigen::Matrix3d s = (r + Eigen::Matrix3d::Identity()) / 2.0;
    int i = 0;
    s.diagonal().maxCoeff(&i);
    Vec3 axis = s.col(i) / std::sqrt(std::max(s(i, i), 1e-300));
    return axis.normalized() * t;
  }
  return v * (t / (2.0 * std::sin(t)));
}

Eigen::Matrix3d left_jacobian(const Vec3& w) {
  const double t = w.norm();
  const Eigen::Matrix3d k = skew(w);
  const double a = t < 1e-6 ? 0.5 - t * t / 24.0 : (1.0 - std::cos(t)) / (t * t);
  const double b = t < 1e-6 ? 1.0 / 6.0 - t * t / 120.0 : (t - std::sin(t)) / (t * t * t);
  return Eigen::Matrix3d::Identity() + a * k + b * k * k;
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace helmcal::calibration

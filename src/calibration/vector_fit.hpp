#pragma once
// The vector calibration: the field the coils applied is known as a vector, so fit
//   b_fixture = R . g(raw)
// where g is the paper's inverse model (its 12 constants, on data normalised by the field
// magnitude F) and R the rotation of the sensor against the fixture (the satellite's body), 3 more
// parameters. A scalar fit cannot see R at all: |R v| = |v|.
//
// Residual of point i, in the sensor frame (R is orthogonal, so the sum of squares is the same as
// in the fixture frame and the Jacobian in k does not depend on the parameters):
//   r_i = g(k, x_i) - R^T c_i,   c_i = b_i + O_i e   (three residuals per point)
// with b_i the applied field (fixture frame, normalised), O_i the fixture orientation of the point
// (identity outside campaigns) and e the residual field the Earth-field estimate left (coil frame,
// normalised; fitted only in campaigns, where two or more orientations tell it apart from A).
// R = exp([w]x) R0: R0 the rotation nearest the linear least-squares map raw -> b (a start that
// works for any mounting), w refined by Levenberg-Marquardt with the analytic Jacobian
//   dr/dk = d g / d k,   dr/dw = -R^T [c]x J_l(w),   dr/de = -R^T O_i.
// Parameter order: Cx..Ozx, w_x, w_y, w_z, then e_x, e_y, e_z in campaigns.
#include <optional>
#include <vector>

#include "calibration/result.hpp"

namespace helmcal::calibration {

struct VectorPoint {
  Vec3 raw = Vec3::Zero();       // sensor reading / F
  Vec3 applied = Vec3::Zero();   // applied field in the fixture frame / F
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();  // O_i (campaigns)
};

struct VectorFitSettings {
  int max_iterations = 100;
  bool fit_residual_field = false;  // campaigns: fit e too (needs two or more orientations)
};

struct VectorFit {
  FitResult fit;                 // constants, their sigma and the 12x12 covariance block
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 rotation_sigma_rad = Vec3::Zero();  // 1-sigma of the small rotation about x, y, z (fixture frame)
  // The full covariance of that small rotation (fixture frame, rad^2): rotation_sigma_rad is the
  // root of its diagonal. NaN when the fit could not tell the rotation.
  Eigen::Matrix3d rotation_covariance_rad2 = Eigen::Matrix3d::Zero();
  std::optional<Vec3> residual_field;        // e, normalised (campaigns)
  std::optional<Vec3> residual_field_sigma;  // its 1-sigma, normalised
};

// Needs more than (parameters / 3) points; the caller checks counts and gives the message.
VectorFit fit_vector(const std::vector<VectorPoint>& points, const VectorFitSettings& settings);

// b_fixture = R . g(raw), normalised.
Vec3 apply_vector(const Constants& k, const Eigen::Matrix3d& rotation, const Vec3& raw);

}  // namespace helmcal::calibration

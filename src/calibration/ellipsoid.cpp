#include "calibration/ellipsoid.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "calibration/calibrate.hpp"
#include "calibration/cross_validation.hpp"
#include "calibration/error_stats.hpp"
#include "calibration/heading.hpp"
#include "calibration/preprocess.hpp"
#include "common/error.hpp"

namespace helmcal::calibration {

EllipsoidFit fit_ellipsoid(const std::vector<Vec3>& raw) {
  using Mat10 = Eigen::Matrix<double, 10, 10>;
  using Vec10 = Eigen::Matrix<double, 10, 1>;
  EllipsoidFit out;
  if (raw.size() < 10) return out;
  Mat10 s = Mat10::Zero();
  for (const Vec3& v : raw) {
    const double x = v.x(), y = v.y(), z = v.z();
    Vec10 d;
    d << x * x, y * y, z * z, 2 * y * z, 2 * x * z, 2 * x * y, 2 * x, 2 * y, 2 * z, 1.0;
    // The lower triangle only, mirrored below: the same products summed in the same order (so
    // the same bits), 55 of the 100 per row. On 10^6 rows this scatter was about a tenth of lm
    // (Eigen's rankUpdate for it was slower still: 10 %, not inlined).
    for (int c = 0; c < 10; ++c)
      for (int r = c; r < 10; ++r) s(r, c) += d(r) * d(c);
  }
  s = s.selfadjointView<Eigen::Lower>();
  const Eigen::Matrix<double, 6, 6> s11 = s.topLeftCorner<6, 6>();
  const Eigen::Matrix<double, 6, 4> s12 = s.topRightCorner<6, 4>();
  const Eigen::Matrix4d s22 = s.bottomRightCorner<4, 4>();
  // The constraint matrix of Li & Griffiths with k = 4.
  Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
  c.topLeftCorner<3, 3>() << -1, 1, 1, 1, -1, 1, 1, 1, -1;
  c.bottomRightCorner<3, 3>() = -4.0 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix4d s22_inv = s22.inverse();
  const Eigen::Matrix<double, 6, 6> schur = s11 - s12 * s22_inv * s12.transpose();
  const Eigen::Matrix<double, 6, 6> reduced = c.inverse() * schur;
  const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> eig(reduced);
  // Li & Griffiths: the solution is the eigenvector with v^T C v > 0 (the constraint can be met)
  // and the least algebraic error v^T S v / v^T C v. With noise that is the one positive
  // eigenvalue; on exact data it is the eigenvalue 0, whose sign rounding decides, so the test is
  // on the ratio rather than on the eigenvalue's sign.
  int best = -1;
  double best_ratio = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i) {
    const auto l = eig.eigenvalues()(i);
    if (!(std::abs(l.imag()) < 1e-12 * (1.0 + std::abs(l.real())))) continue;
    const Eigen::Matrix<double, 6, 1> v = eig.eigenvectors().col(i).real();
    const double constraint = v.dot(c * v);
    if (!(constraint > 0.0)) continue;
    const double ratio = v.dot(schur * v) / constraint;
    if (ratio < best_ratio) {
      best_ratio = ratio;
      best = i;
    }
  }
  if (best < 0) return out;
  const Eigen::Matrix<double, 6, 1> v1 = eig.eigenvectors().col(best).real();
  const Eigen::Vector4d v2 = -s22_inv * s12.transpose() * v1;
  Eigen::Matrix3d q;
  q << v1(0), v1(5), v1(4), v1(5), v1(1), v1(3), v1(4), v1(3), v1(2);
  const Vec3 u = v2.head<3>();
  const double d = v2(3);
  const Eigen::Matrix3d q_inv = q.inverse();
  const double scale = u.dot(q_inv * u) - d;
  const Eigen::Matrix3d shape = q / scale;  // sign-free: q and scale flip together
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> se(shape);
  if (se.info() != Eigen::Success || !(se.eigenvalues().minCoeff() > 0.0)) return out;
  out.offset = -q_inv * u;
  out.matrix = se.eigenvectors() * se.eigenvalues().cwiseSqrt().asDiagonal() *
               se.eigenvectors().transpose();
  out.ok = out.offset.allFinite() && out.matrix.allFinite();
  return out;
}

Vec3 apply_ellipsoid(const EllipsoidFit& fit, const Vec3& raw) {
  return fit.matrix * (raw - fit.offset);
}

EllipsoidMetrics ellipsoid_metrics(const std::vector<Vec3>& corrected,
                                   const std::vector<Vec3>& applied, double field_ut) {
  EllipsoidMetrics m;
  const ErrorStats stats = error_stats(magnitude_deltas(corrected), field_ut);
  m.std_ut = stats.std_ut;
  m.pp_ut = stats.pp_ut;
  m.rms_ut = m.heading_max_deg = std::numeric_limits<double>::quiet_NaN();
  if (!applied.empty() && applied.size() == corrected.size()) {
    double sq = 0.0;
    for (std::size_t i = 0; i < corrected.size(); ++i)
      sq += (corrected[i] - applied[i]).squaredNorm();
    m.rms_ut = std::sqrt(sq / static_cast<double>(corrected.size())) * field_ut;
    if (const auto h = heading_error(corrected, applied)) m.heading_max_deg = h->max_deg;
  }
  return m;
}

EllipsoidReport calibrate_ellipsoid(const std::vector<Sample>& samples,
                                    const CalibrationOptions& options) {
  validate(options);
  const PreparedData data = prepare(samples, options.field_ut, options.seed);
  if (static_cast<int>(data.raw.size()) < kMinimumPoints)
    throw InputError(fmt::format(
        "{} distinct usable points, fewer than the {} the ellipsoid comparison needs; measure "
        "more field directions over the sphere",
        data.raw.size(), kMinimumPoints));
  const EllipsoidFit fit = fit_ellipsoid(data.raw);
  if (!fit.ok)
    throw InputError("the readings do not lie on an ellipsoid (the algebraic fit found none): "
                     "check that the sweep covers the sphere at one field magnitude");
  std::vector<Vec3> corrected, applied;
  bool all_applied = true;
  for (std::size_t i = 0; i < data.raw.size(); ++i) {
    corrected.push_back(apply_ellipsoid(fit, data.raw[i]));
    if (data.applied[i]) applied.push_back(*data.applied[i]);
    else all_applied = false;
  }
  if (!all_applied) applied.clear();
  EllipsoidReport out;
  out.offset_ut = fit.offset * options.field_ut;
  out.matrix = fit.matrix;
  out.metrics = ellipsoid_metrics(corrected, applied, options.field_ut);
  out.cross_validation = cross_validate_ellipsoid(data.raw, options.field_ut);
  return out;
}

}  // namespace helmcal::calibration

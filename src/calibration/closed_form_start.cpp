#include "calibration/closed_form_start.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "calibration/ellipsoid.hpp"
#include "calibration/inverse_model.hpp"

namespace helmcal::calibration {

bool constants_from_ellipsoid(const Vec3& centre, const Eigen::Matrix3d& m, Constants& out) {
  // M = L^T L with L lower-triangular: with P the exchange matrix (P = P^T = P^-1), P M P is
  // factored by the ordinary Cholesky as G G^T (G lower), and L = P G^T P is lower-triangular
  // with L^T L = P G G^T P = M.
  Eigen::Matrix3d p = Eigen::Matrix3d::Zero();
  p(0, 2) = p(1, 1) = p(2, 0) = 1.0;
  const Eigen::LLT<Eigen::Matrix3d> llt(p * m * p);
  if (llt.info() != Eigen::Success || !centre.allFinite()) return false;
  const Eigen::Matrix3d g = llt.matrixL();
  const Eigen::Matrix3d l = p * g.transpose() * p;
  if (!l.allFinite() || !(l.diagonal().minCoeff() > 0.0)) return false;
  Constants k;
  k.C.setZero();
  k.B = l.diagonal();
  k.O_yx = l(1, 0);
  k.O_zx = l(2, 0);
  k.O_zy = l(2, 1);
  k.A = -(l.triangularView<Eigen::Lower>() * centre);
  out = k;
  return true;
}

bool fit_sphere(const std::vector<Vec3>& raw, Vec3& centre, double& radius) {
  if (raw.size() < 4) return false;
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  for (const Vec3& x : raw) {
    const Eigen::Vector4d row(2.0 * x.x(), 2.0 * x.y(), 2.0 * x.z(), 1.0);
    ata.noalias() += row * row.transpose();
    atb += x.squaredNorm() * row;
  }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(ata);
  if (!lu.isInvertible()) return false;
  const Eigen::Vector4d s = lu.solve(atb);
  centre = s.head<3>();
  const double r2 = s(3) + centre.squaredNorm();
  if (!(r2 > 0.0) || !centre.allFinite()) return false;
  radius = std::sqrt(r2);
  return true;
}

namespace {

double objective(const Constants& k, const std::vector<Vec3>& raw) {
  double ssr = 0.0;
  for (const Vec3& x : raw) {
    const double r = correct(k, x).norm() - 1.0;
    ssr += r * r;
  }
  return std::isfinite(ssr) ? ssr : std::numeric_limits<double>::infinity();
}

}  // namespace

StartEstimate closed_form_start(const std::vector<Vec3>& raw) {
  StartEstimate best;
  double best_ssr = std::numeric_limits<double>::infinity();
  if (const EllipsoidFit e = fit_ellipsoid(raw); e.ok) {
    Constants k;
    // fit_ellipsoid gives |W (x - o)| = 1 with W symmetric: M = W^T W.
    if (constants_from_ellipsoid(e.offset, e.matrix.transpose() * e.matrix, k)) {
      best_ssr = objective(k, raw);
      best = {k, e.offset, "ellipsoid"};
    }
  }
  Vec3 centre;
  double radius = 0.0;
  if (fit_sphere(raw, centre, radius)) {
    Constants k;
    k.B = Vec3::Constant(1.0 / radius);
    k.A = -centre / radius;
    if (const double ssr = objective(k, raw); ssr < best_ssr) {
      best_ssr = ssr;
      best = {k, centre, "sphere"};
    }
  }
  return best;
}

}  // namespace helmcal::calibration

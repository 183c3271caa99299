#include "calibration/vector_fit.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "calibration/inverse_model.hpp"
#include "calibration/levenberg_marquardt.hpp"
#include "calibration/rotation.hpp"
#include "calibration/uncertainty.hpp"

namespace helmcal::calibration {

namespace {

// The model's rows are linear in the constants: g_a = sum_j M_aj k_j with a few non-zero M_aj.
// Columns in parameter order Cx Cy Cz Bx By Bz Ax Ay Az Oyx Ozy Ozx.
struct SparseRow {
  int count = 0;
  int column[5] = {};
  double value[5] = {};
};

std::array<SparseRow, 3> model_rows(const Vec3& x) {
  std::array<SparseRow, 3> m;
  m[0] = {3, {0, 3, 6}, {x.x() * x.x() * x.x(), x.x(), 1.0}};
  m[1] = {4, {1, 4, 7, 9}, {x.y() * x.y() * x.y(), x.y(), 1.0, x.x()}};
  m[2] = {5, {2, 5, 8, 10, 11}, {x.z() * x.z() * x.z(), x.z(), 1.0, x.y(), x.x()}};
  return m;
}

Eigen::Matrix3d start_rotation(const std::vector<VectorPoint>& points) {
  // Linear least squares b ~ M x + t; its nearest rotation starts the fit near the true mounting.
  Eigen::Matrix4d xtx = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 3> xtb = Eigen::Matrix<double, 4, 3>::Zero();
  for (const VectorPoint& p : points) {
    const Eigen::Vector4d x(p.raw.x(), p.raw.y(), p.raw.z(), 1.0);
    xtx += x * x.transpose();
    xtb += x * p.applied.transpose();
  }
  const Eigen::Matrix<double, 4, 3> sol = xtx.ldlt().solve(xtb);
  const Eigen::Matrix3d m = sol.topRows<3>().transpose();
  return m.allFinite() ? nearest_rotation(m) : Eigen::Matrix3d::Identity();
}

template <int N>
struct VectorProblem {
  const std::vector<VectorPoint>* points;
  Eigen::Matrix3d r0;
  Eigen::Matrix<double, kParameterCount, kParameterCount> model_gram;  // sum M^T M: constant

  static constexpr bool kWithField = N == kParameterCount + 6;

  Eigen::Matrix3d rotation(const Eigen::Matrix<double, N, 1>& p) const {
    return rotation_exp(p.template segment<3>(kParameterCount)) * r0;
  }

  NormalEquations<N> operator()(const Eigen::Matrix<double, N, 1>& p) const {
    constexpr int kExtra = N - kParameterCount;
    const Constants k = Constants::from_vector(p.template head<kParameterCount>());
    const Vec3 w = p.template segment<3>(kParameterCount);
    const Eigen::Matrix3d rt = (rotation_exp(w) * r0).transpose();
    const Eigen::Matrix3d jl = left_jacobian(w);
    Vec3 e = Vec3::Zero();
    if constexpr (kWithField) e = p.template tail<3>();
    NormalEquations<N> ne;
    ne.jtj.template topLeftCorner<kParameterCount, kParameterCount>() = model_gram;
    Eigen::Matrix<double, kParameterCount, kExtra> cross =
        Eigen::Matrix<double, kParameterCount, kExtra>::Zero();
    Eigen::Matrix<double, kExtra, kExtra> extra = Eigen::Matrix<double, kExtra, kExtra>::Zero();
    Eigen::Matrix<double, 3, kExtra> d;
    for (const VectorPoint& pt : *points) {
      const Vec3 c = kWithField ? Vec3(pt.applied + pt.orientation * e) : pt.applied;
      const Vec3 r = correct(k, pt.raw) - rt * c;
      d.template leftCols<3>() = -rt * skew(c) * jl;
      if constexpr (kWithField) d.template rightCols<3>() = -rt * pt.orientation;
      const auto m = model_rows(pt.raw);
      for (int a = 0; a < 3; ++a)
        for (int s = 0; s < m[a].count; ++s) {
          cross.row(m[a].column[s]).noalias() += m[a].value[s] * d.row(a);
          ne.jtr(m[a].column[s]) += m[a].value[s] * r(a);
        }
      extra.noalias() += d.transpose() * d;
      ne.jtr.template tail<kExtra>().noalias() += d.transpose() * r;
      ne.weighted_ssr += r.squaredNorm();
      ne.r_min = std::min(ne.r_min, r.minCoeff());
      ne.r_max = std::max(ne.r_max, r.maxCoeff());
      ne.r_sum += r.sum();
      ne.r_sq += r.squaredNorm();
    }
    ne.jtj.template topRightCorner<kParameterCount, kExtra>() = cross;
    ne.jtj.template bottomLeftCorner<kExtra, kParameterCount>() = cross.transpose();
    ne.jtj.template bottomRightCorner<kExtra, kExtra>() = extra;
    ne.n = 3 * points->size();
    return ne;
  }
};

template <int N>
VectorFit solve(const std::vector<VectorPoint>& points, const VectorFitSettings& settings) {
  VectorProblem<N> problem{&points, start_rotation(points), {}};
  problem.model_gram.setZero();
  for (const VectorPoint& pt : points) {
    const auto m = model_rows(pt.raw);
    for (int a = 0; a < 3; ++a)
      for (int s = 0; s < m[a].count; ++s)
        for (int t = 0; t < m[a].count; ++t)
          problem.model_gram(m[a].column[s], m[a].column[t]) += m[a].value[s] * m[a].value[t];
  }
  Eigen::Matrix<double, N, 1> start = Eigen::Matrix<double, N, 1>::Zero();
  start.template head<kParameterCount>() = Constants::identity().to_vector();
  LmSettings lm;
  lm.max_iterations = settings.max_iterations;
  LmOutcome<N> outcome = levenberg_marquardt_on<N>(problem, start, lm);
  const Uncertainty<N> u =
      uncertainty<N>(outcome.at_solution.jtj, outcome.at_solution.weighted_ssr, 3 * points.size());

  VectorFit out;
  FitResult& fit = out.fit;
  fit.solver = settings.fit_residual_field ? "lm-vector-joint" : "lm-vector";
  fit.iterations = outcome.iterations;
  fit.converged = outcome.converged && outcome.params.allFinite();
  fit.stop_reason = outcome.stop_reason;
  fit.history = std::move(outcome.history);
  fit.constants = Constants::from_vector(outcome.params.template head<kParameterCount>());
  fit.sigma = Constants::from_vector(u.sigma.template head<kParameterCount>());
  fit.covariance = u.covariance.template topLeftCorner<kParameterCount, kParameterCount>();
  fit.correlation = u.correlation.template topLeftCorner<kParameterCount, kParameterCount>();
  fit.residual_sigma = u.residual_sigma;
  const Vec3 w = outcome.params.template segment<3>(kParameterCount);
  out.rotation = problem.rotation(outcome.params);
  // The covariance of w, carried to the small rotation it causes in the fixture frame.
  const Eigen::Matrix3d jl = left_jacobian(w);
  const Eigen::Matrix3d cov_w = u.covariance.template block<3, 3>(kParameterCount, kParameterCount);
  out.rotation_covariance_rad2 = jl * cov_w * jl.transpose();
  out.rotation_sigma_rad = out.rotation_covariance_rad2.diagonal().cwiseMax(0.0).cwiseSqrt();
  if (!cov_w.allFinite()) {
    out.rotation_sigma_rad.setConstant(std::numeric_limits<double>::quiet_NaN());
    out.rotation_covariance_rad2.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  if constexpr (N == kParameterCount + 6) {
    out.residual_field = outcome.params.template tail<3>();
    out.residual_field_sigma = u.sigma.template tail<3>();
  }
  return out;
}

}  // namespace

VectorFit fit_vector(const std::vector<VectorPoint>& points, const VectorFitSettings& settings) {
  return settings.fit_residual_field ? solve<kParameterCount + 6>(points, settings)
                                     : solve<kParameterCount + 3>(points, settings);
}

Vec3 apply_vector(const Constants& k, const Eigen::Matrix3d& rotation, const Vec3& raw) {
  return rotation * correct(k, raw);
}

}  // namespace helmcal::calibration

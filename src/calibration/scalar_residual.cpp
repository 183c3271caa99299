#include "calibration/scalar_residual.hpp"

#include <algorithm>
#include <cmath>

#include "calibration/uncertainty.hpp"

namespace helmcal::calibration {

NormalEquations<kParameterCount> scalar_normal_equations(const std::vector<Vec3>& raw,
                                                         const ParameterVector& p,
                                                         const std::vector<double>* weights) {
  constexpr int kBlock = 256;
  NormalEquations<kParameterCount> ne;
  const double cx = p(0), cy = p(1), cz = p(2), bx = p(3), by = p(4), bz = p(5), ax = p(6),
               ay = p(7), az = p(8), oyx = p(9), ozy = p(10), ozx = p(11);
  Eigen::Matrix<double, kParameterCount, kBlock> block;
  int filled = 0;
  const auto flush = [&] {
    // The lower triangle only (J^T W J is symmetric): half the products.
    if (filled == kBlock)
      ne.jtj.selfadjointView<Eigen::Lower>().rankUpdate(block);
    else if (filled > 0)
      ne.jtj.selfadjointView<Eigen::Lower>().rankUpdate(block.leftCols(filled));
    filled = 0;
  };
  const std::size_t n = raw.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double x = raw[i].x(), y = raw[i].y(), z = raw[i].z();
    const double x3 = x * x * x, y3 = y * y * y, z3 = z * z * z;
    const double vx = cx * x3 + bx * x + ax;
    const double vy = cy * y3 + by * y + ay + oyx * x;
    const double vz = cz * z3 + bz * z + az + ozy * y + ozx * x;
    const double t = std::sqrt(vx * vx + vy * vy + vz * vz);
    const double inv = t > 0.0 ? 1.0 / t : 0.0;
    const double r = t - 1.0;
    const double w = weights ? (*weights)[i] : 1.0;
    // sqrt(w) in the block so that block * block^T is J^T W J.
    const double sw = weights ? std::sqrt(w) : 1.0;
    const double ux = vx * inv, uy = vy * inv, uz = vz * inv;
    double* j = block.col(filled).data();
    j[0] = ux * x3, j[1] = uy * y3, j[2] = uz * z3, j[3] = ux * x, j[4] = uy * y, j[5] = uz * z;
    j[6] = ux, j[7] = uy, j[8] = uz, j[9] = uy * x, j[10] = uz * y, j[11] = uz * x;
    ne.jtr.noalias() += (w * r) * block.col(filled);
    if (weights)
      for (int c = 0; c < kParameterCount; ++c) j[c] *= sw;
    ne.weighted_ssr += w * r * r;
    ne.r_min = std::min(ne.r_min, r);
    ne.r_max = std::max(ne.r_max, r);
    ne.r_sum += r;
    ne.r_sq += r * r;
    if (++filled == kBlock) flush();
  }
  flush();
  ne.jtj = ne.jtj.selfadjointView<Eigen::Lower>();
  ne.n = n;
  return ne;
}

void attach_solution(FitResult& fit, const ParameterVector& p, const std::vector<Vec3>& raw,
                     const std::vector<double>* weights) {
  attach_solution(fit, p, scalar_normal_equations(raw, p, weights));
}

void attach_solution(FitResult& fit, const ParameterVector& p,
                     const NormalEquations<kParameterCount>& ne) {
  const Uncertainty<kParameterCount> u = uncertainty<kParameterCount>(ne.jtj, ne.weighted_ssr, ne.n);
  fit.constants = Constants::from_vector(p);
  fit.sigma = Constants::from_vector(u.sigma);
  fit.covariance = u.covariance;
  fit.correlation = u.correlation;
  fit.residual_sigma = u.residual_sigma;
}

}  // namespace helmcal::calibration

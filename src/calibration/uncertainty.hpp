#pragma once
// Parameter uncertainty of a least-squares fit: covariance sigma^2 (J^T W J)^-1 with
// sigma^2 = SSR / (n - p), the residual variance the data themselves show. This is honest when
// the residuals are independent and of one variance; the honesty test checks it against the
// spread of estimates over many noise draws.
#include <Eigen/Core>
#include <cmath>

#include "calibration/dense_solve.hpp"

namespace helmcal::calibration {

template <int N>
struct Uncertainty {
  Eigen::Matrix<double, N, N> covariance = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, N> correlation = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, 1> sigma = Eigen::Matrix<double, N, 1>::Zero();
  double residual_sigma = 0.0;
};

template <int N>
Uncertainty<N> uncertainty(const Eigen::Matrix<double, N, N>& jtj, double weighted_ssr,
                           std::size_t n) {
  Uncertainty<N> u;
  if (n <= static_cast<std::size_t>(N)) return u;
  const double variance = weighted_ssr / static_cast<double>(n - N);
  u.residual_sigma = std::sqrt(variance);
  // Full-pivot LU: a singular J^T J (constants the data cannot see) shows as non-finite sigma
  // rather than as a silently wrong number.
  const std::optional<Eigen::MatrixXd> inverse = full_pivot_inverse(jtj);
  if (!inverse) {
    u.covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
    u.correlation = u.covariance;
    u.sigma.setConstant(std::numeric_limits<double>::quiet_NaN());
    return u;
  }
  u.covariance = variance * *inverse;
  u.sigma = u.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const double d = u.sigma(i) * u.sigma(j);
      u.correlation(i, j) = d > 0.0 ? u.covariance(i, j) / d : 0.0;
    }
  return u;
}

}  // namespace helmcal::calibration

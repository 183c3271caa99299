#include "calibration/dense_solve.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace helmcal::calibration {

Eigen::VectorXd solve_symmetric(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) { return a.ldlt().solve(b); }

std::optional<Eigen::MatrixXd> full_pivot_inverse(const Eigen::MatrixXd& a) {
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  if (!lu.isInvertible()) return std::nullopt;
  return lu.inverse();
}

}  // namespace helmcal::calibration

#pragma once
// The small dense decompositions the fits need (a Levenberg-Marquardt step, a covariance), at
// run-time size, compiled once here. Taken at each fit's fixed size, Eigen's LDLT and full-pivot
// LU were instantiated again for every parameter count (12, 15, 18): a quarter of this module's
// compile time (docs/architecture.md, "The build"). At these sizes a solve costs microseconds;
// the pass over the data that builds J^T J stays at fixed size, where the time goes.
#include <Eigen/Core>
#include <optional>

namespace helmcal::calibration {

// x with a x = b for a symmetric a (LDLT with pivoting). Not finite when a is singular.
Eigen::VectorXd solve_symmetric(const Eigen::MatrixXd& a, const Eigen::VectorXd& b);

// a^-1 by full-pivot LU; none when a is not invertible (a constant the data cannot see).
std::optional<Eigen::MatrixXd> full_pivot_inverse(const Eigen::MatrixXd& a);

}  // namespace helmcal::calibration

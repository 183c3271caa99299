#pragma once
// The two solvers of the scalar calibration, one result type. Both minimise
// sum_i w_i (T_i - 1)^2 / 2 over normalised, averaged points, from the paper's start point
// C = 0, B = 1, A = 0, O = 0.
#include <vector>

#include "calibration/calibration_options.hpp"
#include "calibration/result.hpp"

namespace helmcal::calibration {

// Levenberg-Marquardt with the analytic Jacobian; with options.huber, iteratively reweighted
// (Huber weights from a robust MAD scale) until the weights settle.
FitResult solve_lm(const std::vector<Vec3>& raw_normalised, const CalibrationOptions& options);

// The paper's per-sample back-propagation (eqs. 2.2-2.4): for each point in the (already
// shuffled) order, k -= alpha * dE/dk with E = (T - 1)^2 / 2. Fixed order and constant alpha make
// the iterates settle on a limit cycle, so the stated criterion is:
//   converged when no constant moves by more than 1e-9 (normalised) over a whole epoch,
// else stop at options.max_epochs (not converged). Non-finite constants or |delta| > 1e3 stop it
// as diverged. history has one entry per epoch, from the deltas seen during that epoch.
FitResult solve_sgd(const std::vector<Vec3>& raw_normalised, const CalibrationOptions& options);

// Robust scale 1.4826 * MAD and the Huber weights min(1, k s / |r|).
std::vector<double> huber_weights(const std::vector<double>& residuals, double k);

inline constexpr double kSgdStepTolerance = 1e-9;
// The largest alpha |dT/dk|^2 a per-sample step may have (below 2, the stability bound of the
// plain rule, with margin): solver_sgd.cpp shortens a step that would exceed it.
inline constexpr double kSgdStableGain = 1.0;

}  // namespace helmcal::calibration

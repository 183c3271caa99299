#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "calibration/closed_form_start.hpp"
#include "calibration/scalar_residual.hpp"
#include "calibration/solvers.hpp"

namespace helmcal::calibration {

FitResult solve_sgd(const std::vector<Vec3>& raw, const CalibrationOptions& options) {
  FitResult fit;
  fit.solver = "sgd";
  // Plain doubles in parameter order (Cx Cy Cz Bx By Bz Ax Ay Az Oyx Ozy Ozx): the update below
  // is the inner loop and must stay free of temporaries.
  // From the closed-form estimate (closed_form_start.hpp), as lm: the identity start falls into
  // the trivial minimum when the offset is near the field.
  const StartEstimate start = closed_form_start(raw);
  fit.start = start.constants;
  fit.start_centre = start.centre;
  fit.start_method = start.method;
  std::array<double, kParameterCount> k{};
  {
    const ParameterVector s = start.constants.to_vector();
    for (int j = 0; j < kParameterCount; ++j) k[j] = s(j);
  }
  const double alpha = options.learning_rate;
  std::vector<double> weights(raw.size(), 1.0);
  std::vector<double> epoch_residuals(options.huber ? raw.size() : 0);
  fit.stop_reason = fmt::format(
      "epoch cap ({}) reached before the constants settled: raise --epochs, or use --solver lm "
      "(the least-squares optimum in a few iterations)",
      options.max_epochs);
  bool diverged = false;
  for (int epoch = 1; epoch <= options.max_epochs; ++epoch) {
    const std::array<double, kParameterCount> start = k;
    double r_min = std::numeric_limits<double>::infinity(), r_max = -r_min, r_sum = 0, r_sq = 0;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const double x = raw[i].x(), y = raw[i].y(), z = raw[i].z();
      const double x3 = x * x * x, y3 = y * y * y, z3 = z * z * z;
      const double vx = k[0] * x3 + k[3] * x + k[6];
      const double vy = k[1] * y3 + k[4] * y + k[7] + k[9] * x;
      const double vz = k[2] * z3 + k[5] * z + k[8] + k[10] * y + k[11] * x;
      const double t = std::sqrt(vx * vx + vy * vy + vz * vz);
      const double delta = t - 1.0;
      r_min = std::min(r_min, delta);
      r_max = std::max(r_max, delta);
      r_sum += delta;
      r_sq += delta * delta;
      if (options.huber) epoch_residuals[i] = delta;
      // dE/dk = (T - 1) dT/dk, dT/dk = (v / T) . dv/dk.
      double c = t > 0.0 ? alpha * weights[i] * delta / t : 0.0;
      // A per-sample step is stable only while alpha |dT/dk|^2 stays below 2; the cubic features
      // grow as |x|^6, so a reading three fields from zero (a large hard-iron offset) makes the
      // paper's alpha diverge. The step is then shortened to keep alpha |dT/dk|^2 at kSgdStableGain
      // (normalised LMS). On data near the unit sphere (the paper's: about 0.15) it never acts,
      // and the epochs are those of the plain rule to the bit.
      if (t > 0.0) {
        const double ux = vx / t, uy = vy / t, uz = vz / t;
        const double grad_sq = ux * ux * (x3 * x3 + x * x + 1.0) + uy * uy * (y3 * y3 + y * y + 1.0 + x * x) +
                               uz * uz * (z3 * z3 + z * z + 1.0 + y * y + x * x);
        if (alpha * grad_sq > kSgdStableGain) c *= kSgdStableGain / (alpha * grad_sq);
      }
      const double gx = c * vx, gy = c * vy, gz = c * vz;
      k[0] -= gx * x3;
      k[3] -= gx * x;
      k[6] -= gx;
      k[1] -= gy * y3;
      k[4] -= gy * y;
      k[7] -= gy;
      k[9] -= gy * x;
      k[2] -= gz * z3;
      k[5] -= gz * z;
      k[8] -= gz;
      k[10] -= gz * y;
      k[11] -= gz * x;
    }
    const double dn = static_cast<double>(std::max<std::size_t>(1, raw.size()));
    const double mean = r_sum / dn;
    fit.history.push_back({epoch, r_min, r_max, std::sqrt(std::max(0.0, r_sq / dn - mean * mean)),
                           0.5 * r_sq / dn});
    fit.iterations = epoch;
    double largest_move = 0.0;
    bool finite = true;
    for (int j = 0; j < kParameterCount; ++j) {
      finite = finite && std::isfinite(k[j]);
      largest_move = std::max(largest_move, std::abs(k[j] - start[j]));
    }
    if (!finite || !(std::max(std::abs(r_min), std::abs(r_max)) < 1e3)) {
      diverged = true;
      fit.stop_reason = "diverged (constants not finite or |delta| > 1000): lower the learning rate";
      break;
    }
    if (largest_move <= kSgdStepTolerance) {
      fit.converged = true;
      fit.stop_reason = "no constant moved by more than 1e-9 over an epoch";
      break;
    }
    // Huber: weights for the next epoch from this epoch's residuals.
    if (options.huber) weights = huber_weights(epoch_residuals, options.huber_k);
  }
  ParameterVector p;
  for (int j = 0; j < kParameterCount; ++j) p(j) = k[j];
  attach_solution(fit, p, raw, options.huber ? &weights : nullptr);
  if (diverged) fit.converged = false;
  return fit;
}

}  // namespace helmcal::calibration

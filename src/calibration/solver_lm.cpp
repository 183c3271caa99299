#include <cmath>

#include "calibration/closed_form_start.hpp"
#include "calibration/scalar_residual.hpp"
#include "calibration/solvers.hpp"

namespace helmcal::calibration {

namespace {

std::vector<double> residuals_at(const ParameterVector& p, const std::vector<Vec3>& raw) {
  const Constants k = Constants::from_vector(p);
  std::vector<double> r;
  r.reserve(raw.size());
  for (const Vec3& x : raw) r.push_back(magnitude_gradient(k, x).magnitude - 1.0);
  return r;
}

}  // namespace

FitResult solve_lm(const std::vector<Vec3>& raw, const CalibrationOptions& options) {
  FitResult fit;
  fit.solver = "lm";
  LmSettings settings;
  settings.max_iterations = options.max_iterations;
  const ScalarResidual residual{&raw};
  // From the closed-form estimate, not the identity: the identity start reaches the trivial
  // minimum (B -> 0) once the offset is near the field (closed_form_start.hpp).
  const StartEstimate start = closed_form_start(raw);
  fit.start = start.constants;
  fit.start_centre = start.centre;
  fit.start_method = start.method;
  LmOutcome<kParameterCount> outcome = levenberg_marquardt<kParameterCount>(
      residual, raw.size(), start.constants.to_vector(), nullptr, settings);
  std::vector<double> weights;
  int iterations = outcome.iterations;
  if (options.huber) {
    // Iteratively reweighted least squares: refit with weights from the last residuals until no
    // weight changes by more than 1e-6 (a handful of rounds in practice).
    for (int round = 0; round < 20; ++round) {
      std::vector<double> next = huber_weights(residuals_at(outcome.params, raw), options.huber_k);
      double change = weights.empty() ? 1.0 : 0.0;
      for (std::size_t i = 0; i < next.size() && !weights.empty(); ++i)
        change = std::max(change, std::abs(next[i] - weights[i]));
      weights = std::move(next);
      if (change <= 1e-6) break;
      auto again = levenberg_marquardt<kParameterCount>(residual, raw.size(), outcome.params,
                                                         &weights, settings);
      iterations += again.iterations;
      again.history.insert(again.history.begin(), outcome.history.begin(), outcome.history.end());
      outcome = std::move(again);
    }
    for (std::size_t i = 0; i < outcome.history.size(); ++i)
      outcome.history[i].iteration = static_cast<int>(i);
  }
  fit.iterations = iterations;
  fit.converged = outcome.converged && outcome.params.allFinite();
  fit.stop_reason = outcome.stop_reason;
  fit.history = std::move(outcome.history);
  attach_solution(fit, outcome.params, raw, weights.empty() ? nullptr : &weights);
  return fit;
}

}  // namespace helmcal::calibration

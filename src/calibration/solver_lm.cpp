#include <cmath>

#include "calibration/closed_form_start.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/scalar_residual.hpp"
#include "calibration/solvers.hpp"

namespace helmcal::calibration {

namespace {

// IRLS stops when no Huber weight changes by more than this between rounds. A weight is at most
// 1; a change of 1e-4 in one of n weights moves the constants by ~1e-4/n of that point's pull,
// far below sigma, while each factor of 10 tighter costs about two more rounds over the data.
constexpr double kHuberWeightTolerance = 1e-4;

std::vector<double> residuals_at(const ParameterVector& p, const std::vector<Vec3>& raw) {
  const Constants k = Constants::from_vector(p);
  std::vector<double> r;
  r.reserve(raw.size());
  // The residual only (no gradient): one of these per reweighting round.
  for (const Vec3& x : raw) r.push_back(correct(k, x).norm() - 1.0);
  return r;
}

}  // namespace

FitResult solve_lm(const std::vector<Vec3>& raw, const CalibrationOptions& options) {
  FitResult fit;
  fit.solver = "lm";
  LmSettings settings;
  settings.max_iterations = options.max_iterations;
  const auto normal_equations = [&raw](const std::vector<double>* w) {
    return [&raw, w](const ParameterVector& p) { return scalar_normal_equations(raw, p, w); };
  };
  // From the closed-form estimate, not the identity: the identity start reaches the trivial
  // minimum (B -> 0) once the offset is near the field (closed_form_start.hpp).
  const StartEstimate start = closed_form_start(raw);
  fit.start = start.constants;
  fit.start_centre = start.centre;
  fit.start_method = start.method;
  // With --huber this unweighted fit is only the first of the reweighting rounds (below).
  LmSettings first = settings;
  if (options.huber) first.relative_ssr_tolerance = 1e-8;
  LmOutcome<kParameterCount> outcome =
      levenberg_marquardt_on<kParameterCount>(normal_equations(nullptr), start.constants.to_vector(), first);
  std::vector<double> weights;
  int iterations = outcome.iterations;
  if (options.huber) {
    // Iteratively reweighted least squares: refit with weights from the last residuals until no
    // weight changes by more than 1e-4 (a handful of rounds in practice). The rounds before the
    // weights settle only need to move towards the next weights, not reach a minimum the next
    // reweighting moves anyway: they stop at a relative SSR change of 1e-8, and the round after
    // the weights settle polishes with the caller's 1e-12 (this, and LM no longer escalating the
    // damping at the optimum, took 2e4 samples from ~17x the plain fit's time to about 2x).
    LmSettings rough = settings;
    rough.relative_ssr_tolerance = 1e-8;
    rough.max_iterations = 1;  // one damped Gauss-Newton step per reweighting: IRLS proper
    bool settled = false;
    for (int round = 0; round < 50; ++round) {
      std::vector<double> next = huber_weights(residuals_at(outcome.params, raw), options.huber_k);
      double change = weights.empty() ? 1.0 : 0.0;
      for (std::size_t i = 0; i < next.size() && !weights.empty(); ++i)
        change = std::max(change, std::abs(next[i] - weights[i]));
      weights = std::move(next);
      if (settled) break;
      settled = change <= kHuberWeightTolerance;
      auto again = levenberg_marquardt_on<kParameterCount>(normal_equations(&weights), outcome.params,
                                                           settled ? settings : rough);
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
  // Unweighted, LM's last normal equations are those at the solution. With --huber the weights
  // were recomputed after the last round, so the covariance takes them: one more pass.
  if (weights.empty())
    attach_solution(fit, outcome.params, outcome.at_solution);
  else
    attach_solution(fit, outcome.params, raw, &weights);
  return fit;
}

}  // namespace helmcal::calibration

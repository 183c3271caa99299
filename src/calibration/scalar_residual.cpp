#include "calibration/scalar_residual.hpp"

#include "calibration/uncertainty.hpp"

namespace helmcal::calibration {

void attach_solution(FitResult& fit, const ParameterVector& p, const std::vector<Vec3>& raw,
                     const std::vector<double>* weights) {
  const NormalEquations<kParameterCount> ne =
      accumulate_normal_equations<kParameterCount>(ScalarResidual{&raw}, raw.size(), p, weights);
  const Uncertainty<kParameterCount> u = uncertainty<kParameterCount>(ne.jtj, ne.weighted_ssr, raw.size());
  fit.constants = Constants::from_vector(p);
  fit.sigma = Constants::from_vector(u.sigma);
  fit.covariance = u.covariance;
  fit.correlation = u.correlation;
  fit.residual_sigma = u.residual_sigma;
}

}  // namespace helmcal::calibration

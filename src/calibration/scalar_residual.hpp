#pragma once
// The residual of the scalar calibration, r_i = |correct(k, x_i)| - 1, as a row function for
// levenberg_marquardt(), and the step that turns a solution into a FitResult with uncertainty.
#include <vector>

#include "calibration/levenberg_marquardt.hpp"
#include "calibration/model_gradient.hpp"
#include "calibration/result.hpp"

namespace helmcal::calibration {

struct ScalarResidual {
  const std::vector<Vec3>* raw;
  void operator()(const ParameterVector& p, std::size_t i, double& r, ParameterVector& j) const {
    const MagnitudeGradient g = magnitude_gradient(Constants::from_vector(p), (*raw)[i]);
    r = g.magnitude - 1.0;
    j = g.d_params;
  }
};

// The normal equations of the scalar residual at p, as accumulate_normal_equations() with
// ScalarResidual gives them, but with the constants unpacked once per pass and the Jacobian rows
// gathered in blocks whose J^T W J is one matrix product (the per-row rank-1 updates and the
// per-row unpacking were most of the time of lm on 10^6 samples).
NormalEquations<kParameterCount> scalar_normal_equations(const std::vector<Vec3>& raw,
                                                         const ParameterVector& p,
                                                         const std::vector<double>* weights);

// Fills constants, sigma, covariance, correlation and residual_sigma of `fit` from the normal
// equations at p (weights as in the fit, or null).
void attach_solution(FitResult& fit, const ParameterVector& p, const std::vector<Vec3>& raw,
                     const std::vector<double>* weights);

// The same from normal equations already accumulated at p (LM's at_solution, when the weights
// are the fit's own): one pass over the data fewer, the same numbers to the bit.
void attach_solution(FitResult& fit, const ParameterVector& p,
                     const NormalEquations<kParameterCount>& at_p);

}  // namespace helmcal::calibration

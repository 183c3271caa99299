#pragma once
// The std of the calibrated delta that sensor noise alone leaves, for these data and this model.
//
// A scalar residual sees only the noise along the field: for per-axis raw noise sigma_N (uT, one
// sample, isotropic) averaged over k_i samples, the residual of point i has std
//   sigma_N / sqrt(k_i) * g_i,   g_i = |J_i^T u_i|  (J_i = d correct / d raw, u_i = unit field),
// and a least-squares fit of p constants to n points absorbs p degrees of freedom, so the expected
// population std of the calibrated deltas is
//   floor = sigma_N * sqrt( mean_i(g_i^2 / k_i) * (n - p) / n ).
// This is the uniform-gain floor (sigma_N / sqrt(k)) g sqrt((n - p) / n) (docs/calibration.md,
// Metrics) with g evaluated per point rather than guessed. (The paper's 0.130 uT uses sqrt(3)
// sigma_N: the noise of the vector, not of its magnitude, and so overstates the floor of a scalar
// residual.)
#include <vector>

#include "calibration/constants.hpp"

namespace helmcal::calibration {

double noise_floor_ut(const Constants& k, const std::vector<Vec3>& raw_normalised,
                      const std::vector<int>& samples_per_point, double noise_ut, int parameters);

}  // namespace helmcal::calibration

#pragma once
// The joint fit (docs/calibration.md, "Joint fit over orientations"): over un-averaged samples taken in several
// fixture orientations, fit the 12 constants together with the residual field e that the
// reversed-current Earth-field estimate left behind. Sample i with applied target b_i (sensor
// frame) and fixture rotation R_i saw b_i + R_i e, so its residual is
//   r_i = |correct(k, raw_i / F)| - |b_i / F + R_i eps|,   eps = e / F (normalised),
// 15 parameters in the order Cx..Ozx, eps_x, eps_y, eps_z. With one orientation e is exactly the
// offset A (both shift the corrected field by a constant), so at least two different rotations
// are required; the paper's three (I, z180, y180) separate them.
#include <vector>

#include "calibration/calibration_options.hpp"
#include "calibration/result.hpp"
#include "calibration/sample.hpp"

namespace helmcal::calibration {

inline constexpr int kJointParameterCount = kParameterCount + 3;

struct JointFitResult {
  FitResult fit;                // the 12 constants, their sigma and 12x12 covariance block
  Vec3 residual_field_ut = Vec3::Zero();
  Vec3 residual_sigma_ut = Vec3::Zero();
  // The full 15x15 correlation, to show how e and A separate.
  Eigen::Matrix<double, kJointParameterCount, kJointParameterCount> correlation =
      Eigen::Matrix<double, kJointParameterCount, kJointParameterCount>::Zero();
  int samples_used = 0;
  int rejected_non_finite = 0;
};

// Uses field_ut, max_iterations, huber and huber_k of options (the solver is always LM).
// Throws InputError for bad options, fewer than 16 finite samples, or fewer than two distinct
// fixture rotations.
JointFitResult fit_joint(const std::vector<OrientedSample>& samples, const CalibrationOptions& options);

}  // namespace helmcal::calibration

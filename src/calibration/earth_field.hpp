#pragma once
// The reversed-current estimate of the ambient (Earth) field E and the coil matrix K, with the
// reference magnetometer at the coil centre (`earth_field` in docs/procedures.md), its checks,
// and the compensation currents that put a target field at the centre.
//
// For axis j, +I_j then -I_j: B+ = E + K[:,j] I_j + o, B- = E - K[:,j] I_j + o (o = reference
// offset), so K[:,j] = (B+ - B-) / (2 I_j) and E_hat = (B+ + B-) / 2 = E + o. Pure maths.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "calibration/constants.hpp"
#include "common/lab_defaults.hpp"

namespace helmcal::calibration {

using Mat3 = Eigen::Matrix3d;

// One axis of the reversal: mean reference readings (coil frame) with +I and -I on that axis.
struct ReversalReading {
  double current_a = 0.0;               // |I| on this axis (A), > 0
  Vec3 plus_ut = Vec3::Zero();
  Vec3 minus_ut = Vec3::Zero();
  Vec3 plus_sem_ut = Vec3::Zero();      // standard error of each mean (std / sqrt(samples))
  Vec3 minus_sem_ut = Vec3::Zero();
};

struct EarthFieldEstimate {
  Vec3 earth_field_ut = Vec3::Zero();        // E_hat = E + reference offset
  Vec3 earth_field_sigma_ut = Vec3::Zero();  // 1-sigma, from the sample noise and the axes' spread
  Mat3 coil_matrix_ut_per_a = Mat3::Identity();
  Mat3 coil_matrix_sigma_ut_per_a = Mat3::Zero();  // 1-sigma of each element, from the sample noise
};

// axes[j] is the reversal on coil axis j. Throws std::invalid_argument for a non-positive current.
EarthFieldEstimate estimate_earth_field(const std::array<ReversalReading, 3>& axes);

// Physical acceptance bounds of an estimate: a rejection names the bound and the value.
struct EarthFieldBounds {
  double earth_field_max_ut = kDefaultEarthFieldMaxUt;  // |E_hat| above this cannot be compensated by design
  double matrix_tolerance = 0.05;       // |K - K_cfg| / |K_cfg diagonal|, per element
  double max_cross_coupling = 0.10;     // |K_ij| / sqrt(K_ii K_jj) for i != j
};

struct Check {
  std::string name;
  bool passed = false;
  std::string detail;
};

std::vector<Check> check_earth_field(const EarthFieldEstimate& estimate, const Mat3& configured_ut_per_a,
                                     const EarthFieldBounds& bounds);

// I = K^-1 (b - E_hat): the currents that make the field at the centre b (coil frame).
Vec3 compensation_currents_a(const Mat3& coil_matrix_ut_per_a, const Vec3& earth_field_ut,
                             const Vec3& target_ut);

// The largest |I_j| per axis that target b can need when all we know of the ambient field is
// |E| <= earth_field_max_ut: |row_j(K^-1) b| + |row_j(K^-1)| E_max. Used to validate a procedure
// before any hardware is touched.
Vec3 worst_case_currents_a(const Mat3& coil_matrix_ut_per_a, const Vec3& target_ut,
                           double earth_field_max_ut);

}  // namespace helmcal::calibration

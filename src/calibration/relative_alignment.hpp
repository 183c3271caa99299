#pragma once
// How the magnetometers of one satellite are rotated against each other, from each sensor's vector
// fit (calibration/vector_fit.hpp) in the same campaign: the flight software needs R_ab, not the
// fixture, once the satellite has left the cage.
//
// Each fit gives R_s (sensor s -> fixture) and the covariance C_s of its small rotation error d_s in
// the fixture frame: R_s' = exp([d_s]x) R_s. For the pair (a, b)
//   R_ab = R_a^T R_b   (b's frame -> a's frame)
//   R_ab' = R_a^T exp(-[d_a]x) exp([d_b]x) R_b ~ exp([R_a^T (d_b - d_a)]x) R_ab,
// so R_ab's small error about a's axes is R_a^T (d_b - d_a) and, the two fits' noise being
// independent (each sensor has its own readings),
//   cov_ab = R_a^T (C_a + C_b) R_a.
//
// What this leaves out:
//  - Errors the two fits share cancel in R_ab, and that is why they are not in cov_ab either: an
//    error of the applied field common to both sensors (the coil matrix K, the coil-to-fixture
//    orientation, the fixture orientation of a campaign step) that rotates it by Q makes each fit
//    find Q R_s instead of R_s, and (Q R_a)^T (Q R_b) = R_a^T R_b. The part of a K error that is
//    not a rotation (scale, skew) goes mostly into each sensor's own scale and orthogonality
//    constants; only what the two mountings make of it differently stays, at second order.
//  - The noise the two sensors share at a point (the coil current's noise, the lab's field
//    fluctuation): it moves both readings alike, so it too mostly cancels; counting it as
//    independent in C_a and C_b makes cov_ab slightly pessimistic, never optimistic.
//  - What neither fit sees: a field that differs between the two sensors' positions (the coils'
//    gradient, a magnetised part near one sensor), and any shift of a mounting after the campaign.
// The residual between the sensors' corrected vectors (pair_residual) is where a field that
// differs between the positions shows.
#include <string>
#include <vector>

#include "calibration/constants.hpp"
#include "calibration/result.hpp"

namespace helmcal::calibration {

struct AlignmentSensor {
  std::string name;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();   // sensor -> fixture (VectorReport::rotation)
  Eigen::Matrix3d rotation_covariance_rad2 = Eigen::Matrix3d::Zero();  // fixture frame
  // Corrected field at each point (fixture frame, uT; R g(raw) F), in the campaign's point order,
  // the same for every sensor. Empty: no residual for this sensor's pairs.
  std::vector<Vec3> corrected_fixture_ut;
};

// |v_a - v_b| per point (uT) between two sensors' corrected vectors, and its rms and max.
struct PairResidual {
  std::vector<double> per_point_ut;
  double rms_ut = 0.0;
  double max_ut = 0.0;
};

struct RelativeAlignment {
  std::string sensor_a;
  std::string sensor_b;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();   // R_ab: b's frame -> a's frame
  Vec3 axis = Vec3::Zero();            // unit, in a's frame; zero when there is no rotation
  double angle_deg = 0.0;
  Eigen::Matrix3d covariance_rad2 = Eigen::Matrix3d::Zero();  // of the small error about a's axes
  Vec3 sigma_deg = Vec3::Zero();       // 1-sigma about a's x, y, z
  PairResidual residual;               // empty per_point_ut when either sensor has no vectors
};

// A sensor's corrected field in the fixture frame (uT) at each point, R g(raw / F) F, from its
// vector calibration and its mean raw reading per point (uT): AlignmentSensor's vectors.
std::vector<Vec3> corrected_fixture_ut(const VectorReport& vector, const std::vector<Vec3>& raw_ut,
                                       double field_ut);

// The pair (a, b). Throws std::invalid_argument when both have corrected vectors in different
// numbers (they must be the same points).
RelativeAlignment relative_alignment(const AlignmentSensor& a, const AlignmentSensor& b);

// Every pair (i, j), i < j, in input order: (0,1), (0,2), ..., (1,2), ...
std::vector<RelativeAlignment> relative_alignments(const std::vector<AlignmentSensor>& sensors);

// Throws std::invalid_argument when the two lists differ in length.
PairResidual pair_residual(const std::vector<Vec3>& a_fixture_ut, const std::vector<Vec3>& b_fixture_ut);

}  // namespace helmcal::calibration

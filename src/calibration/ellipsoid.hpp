#pragma once
// The ellipsoid fit most magnetometer tools use (the `magcal` tool, Li & Griffiths 2004), for
// comparison with the paper's model only: corrected = W (raw - o), o the hard-iron offset and W
// a symmetric soft-iron matrix, fitted algebraically.
//
// Q. Li and J. G. Griffiths, "Least squares ellipsoid specific fitting", Proc. Geometric
// Modeling and Processing 2004, pp. 335-340: fit the quadric
//   a x^2 + b y^2 + c z^2 + 2f yz + 2g xz + 2h xy + 2p x + 2q y + 2r z + d = 0
// by least squares on the algebraic distance under the constraint 4J - I^2 = 1 (I = a + b + c,
// J = ab + bc + ca - f^2 - g^2 - h^2; their k = 4), which makes the quadric an ellipsoid when the
// data are not too far from a sphere. It is a generalised eigenproblem on the 6 quadratic
// coefficients; the linear ones follow. With Q = [[a h g] [h b f] [g f c]] and u = (p, q, r):
//   o = -Q^-1 u,   W = sqrtm(Q / (u^T Q^-1 u - d))   (normalised: |W (raw - o)| = 1).
// The model has no cubic term and no rotation: on the paper's sensor it leaves model error.
#include <vector>

#include "calibration/calibration_options.hpp"
#include "calibration/result.hpp"
#include "calibration/sample.hpp"

namespace helmcal::calibration {

struct EllipsoidFit {
  Vec3 offset = Vec3::Zero();  // normalised
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();
  bool ok = false;             // false when the data do not give an ellipsoid
};

// On normalised points (at least 10).
EllipsoidFit fit_ellipsoid(const std::vector<Vec3>& raw_normalised);

Vec3 apply_ellipsoid(const EllipsoidFit& fit, const Vec3& raw_normalised);

// The whole method on a data set: averaged points as the scalar fit uses, metrics in uT (rms
// and heading against the applied field when every point has it). Throws InputError for fewer
// than 13 points or data that are not an ellipsoid.
EllipsoidReport calibrate_ellipsoid(const std::vector<Sample>& samples,
                                    const CalibrationOptions& options);

// The same metrics for given corrected points (normalised); applied may be empty.
EllipsoidMetrics ellipsoid_metrics(const std::vector<Vec3>& corrected,
                                   const std::vector<Vec3>& applied, double field_ut);

}  // namespace helmcal::calibration

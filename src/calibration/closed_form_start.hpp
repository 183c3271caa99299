#pragma once
// The start of every scalar fit: a closed-form estimate of the paper's constants, so that the
// fit begins in the basin of the physical solution and never near the trivial one.
//
// The paper's model with C = 0 is linear, corrected = L x + A, with L lower-triangular
// (diagonal B, below it Oyx, Ozx, Ozy). |L x + A| = 1 is the ellipsoid |L (x - o)| = 1 with
// centre o = -L^-1 A, i.e. (x - o)^T M (x - o) = 1 with M = L^T L. An algebraic ellipsoid fit
// gives o and M; the "reversed" Cholesky factor M = L^T L with L lower-triangular and a positive
// diagonal is unique, so it gives B and O, and A = -L o (docs/calibration.md derives it).
//
// Why it matters: the model also has the trivial minimum B -> 0, |A| -> 1 (every point corrected
// to the same unit vector). From the identity start LM finds it as soon as the hard-iron offset
// is about 0.8 of the field; from this start, whose corrected points already lie on the unit
// sphere around its centre, it is out of reach.
#include <string>
#include <vector>

#include "calibration/constants.hpp"

namespace helmcal::calibration {

struct StartEstimate {
  Constants constants;           // C = 0
  Vec3 centre = Vec3::Zero();    // the hard-iron centre o in raw normalised units
  std::string method = "identity";  // "ellipsoid", "sphere" or "identity" (too few points)
};

// The constants of the ellipsoid (x - o)^T M (x - o) = 1 (M symmetric positive definite) in
// the model's convention. Returns false when M is not positive definite.
bool constants_from_ellipsoid(const Vec3& centre, const Eigen::Matrix3d& m, Constants& out);

// The sphere |x - o| = r by linear least squares on |x|^2 = 2 o.x + (r^2 - |o|^2).
bool fit_sphere(const std::vector<Vec3>& raw, Vec3& centre, double& radius);

// Both closed forms (Li & Griffiths' ellipsoid, and the sphere), keeping the one with the lower
// sum of (|corrected| - 1)^2, the fit's own objective: the ellipsoid when the data determine it,
// the sphere when they do not (ill-conditioned, too elongated for the constraint, not an
// ellipsoid at all).
StartEstimate closed_form_start(const std::vector<Vec3>& raw_normalised);

}  // namespace helmcal::calibration

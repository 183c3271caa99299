#include "calibration/earth_field.hpp"

#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace helmcal::calibration {

EarthFieldEstimate estimate_earth_field(const std::array<ReversalReading, 3>& axes) {
  EarthFieldEstimate out;
  Vec3 sum = Vec3::Zero();
  Vec3 propagated_var = Vec3::Zero();
  std::array<Vec3, 3> per_axis;
  for (int j = 0; j < 3; ++j) {
    const ReversalReading& r = axes[j];
    if (!(r.current_a > 0.0)) {
      throw std::invalid_argument("reversal current on axis " + std::to_string(j) + " must be > 0");
    }
    out.coil_matrix_ut_per_a.col(j) = (r.plus_ut - r.minus_ut) / (2.0 * r.current_a);
    // Column j is (plus - minus) / 2I: the two means' standard errors add in quadrature.
    out.coil_matrix_sigma_ut_per_a.col(j) =
        (r.plus_sem_ut.array().square() + r.minus_sem_ut.array().square()).sqrt().matrix() / (2.0 * r.current_a);
    per_axis[j] = (r.plus_ut + r.minus_ut) / 2.0;
    sum += per_axis[j];
    propagated_var += (r.plus_sem_ut.array().square() + r.minus_sem_ut.array().square()).matrix() / 4.0;
  }
  out.earth_field_ut = sum / 3.0;
  // Each axis gives its own estimate of E_hat; their spread also catches drift between the axes,
  // which the sample noise alone would hide. Report the larger of the two standard errors.
  Vec3 spread_var = Vec3::Zero();
  for (const Vec3& e : per_axis) spread_var += (e - out.earth_field_ut).array().square().matrix();
  spread_var /= 2.0 * 3.0;  // sample variance (n - 1 = 2) of the mean of n = 3
  const Vec3 propagated = (propagated_var / 9.0).cwiseSqrt();
  out.earth_field_sigma_ut = propagated.cwiseMax(spread_var.cwiseSqrt());
  return out;
}

namespace {
std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}
}  // namespace

std::vector<Check> check_earth_field(const EarthFieldEstimate& estimate, const Mat3& configured,
                                     const EarthFieldBounds& bounds) {
  std::vector<Check> checks;
  const Mat3& k = estimate.coil_matrix_ut_per_a;

  const double e_norm = estimate.earth_field_ut.norm();
  checks.push_back({"earth_field_magnitude", std::isfinite(e_norm) && e_norm <= bounds.earth_field_max_ut,
                    "|E| = " + fmt(e_norm) + " uT, limit " + fmt(bounds.earth_field_max_ut) +
                        " uT (coils.earth_field_max_ut)"});

  bool positive = k.allFinite();
  for (int j = 0; j < 3; ++j) positive = positive && k(j, j) > 0.0;
  checks.push_back({"coil_polarity", positive,
                    "diagonal " + fmt(k(0, 0)) + ", " + fmt(k(1, 1)) + ", " + fmt(k(2, 2)) +
                        " uT/A; a negative value means a coil is wired backwards"});

  double worst_coupling = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i == j) continue;
      const double scale = std::sqrt(std::abs(k(i, i) * k(j, j)));
      worst_coupling = std::max(worst_coupling, scale > 0 ? std::abs(k(i, j)) / scale : INFINITY);
    }
  }
  checks.push_back({"cross_coupling", worst_coupling <= bounds.max_cross_coupling,
                    "largest |K_ij|/sqrt(K_ii K_jj) = " + fmt(worst_coupling) + ", limit " +
                        fmt(bounds.max_cross_coupling)});

  const double scale = configured.diagonal().cwiseAbs().maxCoeff();
  const double deviation = scale > 0 ? (k - configured).cwiseAbs().maxCoeff() / scale : INFINITY;
  checks.push_back({"matches_configured_matrix", deviation <= bounds.matrix_tolerance,
                    "largest |K - K_configured| = " + fmt(deviation * 100.0) + " % of the diagonal, limit " +
                        fmt(bounds.matrix_tolerance * 100.0) + " % (check coils.matrix_ut_per_a)"});
  return checks;
}

Vec3 compensation_currents_a(const Mat3& k, const Vec3& earth_field_ut, const Vec3& target_ut) {
  return k.partialPivLu().solve(target_ut - earth_field_ut);
}

Vec3 worst_case_currents_a(const Mat3& k, const Vec3& target_ut, double earth_field_max_ut) {
  const Mat3 inv = k.inverse();
  Vec3 out;
  for (int j = 0; j < 3; ++j) {
    out(j) = std::abs(inv.row(j).dot(target_ut)) + inv.row(j).norm() * earth_field_max_ut;
  }
  return out;
}

}  // namespace helmcal::calibration

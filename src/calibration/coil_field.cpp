#include "calibration/coil_field.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

namespace helmcal::calibration {
namespace {

constexpr double kPi = 3.14159265358979323846;
// mu0 in uT m / A (the SI value 4 pi 1e-7 T m / A; the 2019 redefinition moves it by < 1e-9).
constexpr double kMu0UtMPerA = 4.0e-7 * kPi * 1e6;

// Complete elliptic integrals K(m) and E(m), parameter m = k^2 < 1, by the arithmetic-geometric
// mean: quadratic convergence, so a handful of steps reach double precision.
void elliptic_k_e(double m, double& k_out, double& e_out) {
  double a = 1.0;
  double b = std::sqrt(1.0 - m);
  double c = std::sqrt(m);
  double sum = 0.5 * c * c;  // sum of 2^(n-1) c_n^2, from n = 0
  double weight = 0.5;
  for (int n = 0; n < 40 && std::abs(c) > 1e-17; ++n) {
    const double an = 0.5 * (a + b);
    c = 0.5 * (a - b);
    b = std::sqrt(a * b);
    a = an;
    weight *= 2.0;
    sum += weight * c * c;
  }
  k_out = kPi / (2.0 * a);
  e_out = k_out * (1.0 - sum);
}

// One circular loop of radius r in the plane z = 0, centred on the z axis, 1 A counter-clockwise
// seen from +z. Field at (rho, z) in uT: {B_rho, B_z}.
void round_loop_field(double r, double rho, double z, double& b_rho, double& b_z) {
  const double s2 = r * r + rho * rho + z * z;
  if (rho < 1e-4 * r) {
    // Near the axis the exact B_rho loses digits (its bracket cancels to order rho^2): use the
    // expansion about the axis instead, B_z = B0 - rho^2 B0'' / 4 and B_rho = -rho B0' / 2, whose
    // next terms are of order rho^4 and rho^3: ~1e-12 of the field at this threshold, as is the
    // exact form's rounding there.
    const double q = r * r + z * z;
    const double c = 0.5 * kMu0UtMPerA * r * r;
    const double b0 = c / (q * std::sqrt(q));
    const double b0_second = 3.0 * c * (4.0 * z * z - r * r) / (q * q * q * std::sqrt(q));
    b_z = b0 - 0.25 * rho * rho * b0_second;
    b_rho = 1.5 * c * z * rho / (q * q * std::sqrt(q));
    return;
  }
  const double alpha2 = s2 - 2.0 * r * rho;
  const double beta2 = s2 + 2.0 * r * rho;
  const double beta = std::sqrt(beta2);
  const double m = 1.0 - alpha2 / beta2;
  double k = 0;
  double e = 0;
  elliptic_k_e(m, k, e);
  const double c = kMu0UtMPerA / kPi;
  b_z = c / (2.0 * alpha2 * beta) * ((r * r - rho * rho - z * z) * e + alpha2 * k);
  b_rho = c * z / (2.0 * alpha2 * beta * rho) * (s2 * e - alpha2 * k);
}

// A straight wire from a to b carrying 1 A, field at p in uT (the closed form of Biot-Savart for
// a finite segment).
Vec3 segment_field(const Vec3& a, const Vec3& b, const Vec3& p) {
  const Vec3 r1 = p - a;
  const Vec3 r2 = p - b;
  const double n1 = r1.norm();
  const double n2 = r2.norm();
  const double denominator = n1 * n2 * (n1 * n2 + r1.dot(r2));
  return kMu0UtMPerA / (4.0 * kPi) * (n1 + n2) / denominator * r1.cross(r2);
}

// A square loop of side s in the plane z = 0, centred, sides along x and y, 1 A counter-clockwise
// seen from +z.
Vec3 square_loop_field(double s, const Vec3& p) {
  const double h = 0.5 * s;
  const Vec3 corners[4] = {{h, -h, 0}, {h, h, 0}, {-h, h, 0}, {-h, -h, 0}};
  Vec3 b = Vec3::Zero();
  for (int i = 0; i < 4; ++i) b += segment_field(corners[i], corners[(i + 1) % 4], p);
  return b;
}

// The loop at height z0 (its own axis = local z), field at local point q.
Vec3 loop_field(const CoilAxisGeometry& pair, double z0, const Vec3& q) {
  const Vec3 local(q.x(), q.y(), q.z() - z0);
  if (pair.shape == CoilShape::square) return square_loop_field(pair.size_m, local);
  const double rho = std::hypot(local.x(), local.y());
  double b_rho = 0;
  double b_z = 0;
  round_loop_field(0.5 * pair.size_m, rho, local.z(), b_rho, b_z);
  if (rho == 0.0) return {0.0, 0.0, b_z};
  return {b_rho * local.x() / rho, b_rho * local.y() / rho, b_z};
}

}  // namespace

Vec3 pair_field_ut_per_ampere_turn(const CoilAxisGeometry& pair, int axis, const Vec3& position_m) {
  // A right-handed local frame whose z is the pair's axis: (x, y, z) -> the cyclic successors.
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  const Vec3 q(position_m[u], position_m[v], position_m[axis]);
  const double half = 0.5 * pair.spacing_m;
  const Vec3 local = loop_field(pair, half, q) + loop_field(pair, -half, q);
  Vec3 out;
  out[u] = local.x();
  out[v] = local.y();
  out[axis] = local.z();
  return out;
}

Mat3 coil_shape_matrix(const CoilGeometry& geometry, const Vec3& position_m) {
  Mat3 s;
  for (int j = 0; j < 3; ++j) {
    const CoilAxisGeometry& pair = geometry.axes[static_cast<std::size_t>(j)];
    const double centre = pair_field_ut_per_ampere_turn(pair, j, Vec3::Zero())[j];
    s.col(j) = pair_field_ut_per_ampere_turn(pair, j, position_m) / centre;
  }
  return s;
}

Mat3 coil_matrix_at(const CoilGeometry& geometry, const Mat3& k_centre_ut_per_a, const Vec3& position_m) {
  if (position_m.isZero(0.0)) return k_centre_ut_per_a;  // exactly, not to rounding
  return coil_shape_matrix(geometry, position_m) * k_centre_ut_per_a;
}

double field_departure_ppm(const CoilGeometry& geometry, const Vec3& position_m) {
  const Mat3 d = coil_shape_matrix(geometry, position_m) - Mat3::Identity();
  return 1e6 * Eigen::JacobiSVD<Mat3>(d).singularValues()[0];
}

}  // namespace helmcal::calibration

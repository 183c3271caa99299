#include "calibration/inverse_model.hpp"

#include <cmath>

namespace helmcal::calibration {

Vec3 correct(const Constants& k, const Vec3& raw) {
  const double x = raw.x(), y = raw.y(), z = raw.z();
  return {k.C.x() * x * x * x + k.B.x() * x + k.A.x(),
          k.C.y() * y * y * y + k.B.y() * y + k.A.y() + k.O_yx * x,
          k.C.z() * z * z * z + k.B.z() * z + k.A.z() + k.O_zy * y + k.O_zx * x};
}

namespace {

// Solves c u^3 + b u = rhs for u. With b > 0 and c >= 0 the cubic is monotonic, so the root is
// unique; Newton from the linear guess converges (the cubic is convex on the side of the root).
double solve_monotonic_cubic(double c, double b, double rhs) {
  double u = rhs / b;
  for (int i = 0; i < 60; ++i) {
    const double f = c * u * u * u + b * u - rhs;
    const double df = 3.0 * c * u * u + b;
    const double step = f / df;
    u -= step;
    if (std::abs(step) <= 1e-16 * (1.0 + std::abs(u))) break;
  }
  return u;
}

}  // namespace

Vec3 distort(const Constants& k, const Vec3& field) {
  const double x = solve_monotonic_cubic(k.C.x(), k.B.x(), field.x() - k.A.x());
  const double y = solve_monotonic_cubic(k.C.y(), k.B.y(), field.y() - k.A.y() - k.O_yx * x);
  const double z =
      solve_monotonic_cubic(k.C.z(), k.B.z(), field.z() - k.A.z() - k.O_zy * y - k.O_zx * x);
  return {x, y, z};
}

}  // namespace helmcal::calibration

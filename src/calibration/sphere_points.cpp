#include "calibration/sphere_points.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace helmcal::calibration {

std::vector<Vec3> equal_area_points(int n) {
  std::vector<Vec3> points;
  if (n <= 0) return points;
  points.reserve(static_cast<std::size_t>(n));
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    // The slice centre in z: equal steps in z are equal areas on a sphere (Archimedes).
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * i;
    points.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return points;
}

std::vector<Vec3> uniform_random_points(int n, std::uint64_t seed) {
  std::vector<Vec3> points;
  if (n <= 0) return points;
  points.reserve(static_cast<std::size_t>(n));
  std::mt19937_64 rng(seed);
  // Drawn from the raw 64-bit stream rather than std::uniform_real_distribution, whose output is
  // implementation-defined: the same seed gives the same points on every compiler.
  auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (int i = 0; i < n; ++i) {
    const double z = 2.0 * unit() - 1.0;
    const double phi = 2.0 * std::numbers::pi * unit();
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    points.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return points;
}

}  // namespace helmcal::calibration

#pragma once
// Hard cases for the scalar fit, generated from the paper's model with known truth: large
// hard-iron offsets, strong soft iron, slow-rotation streams, near-planar recordings, caps.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "calibration/inverse_model.hpp"
#include "calibration/sample.hpp"
#include "calibration/sphere_points.hpp"

namespace helmcal::calibration::testing {

// A sensor with an offset of |A| = offset_fields (in fields, random direction), scales in
// [scale_lo, scale_hi], non-orthogonality up to max_nonorth_deg and small positive cubics.
inline Constants random_sensor(std::uint64_t seed, double offset_fields, double scale_lo = 0.6,
                               double scale_hi = 1.6, double max_nonorth_deg = 10.0,
                               double max_cubic = 0.008) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Constants k;
  for (int i = 0; i < 3; ++i) {
    k.B(i) = scale_lo + (scale_hi - scale_lo) * unit(rng);
    k.C(i) = max_cubic * unit(rng);
  }
  const double o = std::tan(max_nonorth_deg * std::numbers::pi / 180.0);
  k.O_yx = o * (2.0 * unit(rng) - 1.0);
  k.O_zy = o * (2.0 * unit(rng) - 1.0);
  k.O_zx = o * (2.0 * unit(rng) - 1.0);
  Vec3 dir(gauss(rng), gauss(rng), gauss(rng));
  dir.normalize();
  // The corrected field of the zero reading is A: |A| = offset in fields.
  k.A = offset_fields * dir;
  return k;
}

// One reading per direction, field_ut magnitude, per-axis noise; point ids left at -1 (a
// recording without repeats) and no applied field (as a recording in the Earth's field).
inline std::vector<Sample> readings(const Constants& truth, const std::vector<Vec3>& directions,
                                    double field_ut, double noise_ut, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 1);
  std::normal_distribution<double> noise(0.0, noise_ut);
  std::vector<Sample> out;
  out.reserve(directions.size());
  for (const Vec3& d : directions) {
    Sample s;
    s.reading_ut = distort(truth, d.normalized()) * field_ut + Vec3(noise(rng), noise(rng), noise(rng));
    out.push_back(s);
  }
  return out;
}

// A slow free rotation: the direction sweeps from pole to pole `sweeps` times (z a triangle wave,
// uniform in z as the sphere's area is) while turning `turns` times in azimuth, over n rows. At
// 20 000 rows it turns about 0.02 rad a row.
inline std::vector<Vec3> slow_rotation(int n, double turns = 60.0, double sweeps = 3.0) {
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double s = sweeps * t - std::floor(sweeps * t);
    const double z = s < 0.5 ? 1.0 - 4.0 * s : -3.0 + 4.0 * s;
    const double phi = 2.0 * std::numbers::pi * turns * t;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

// Directions within band_deg of the x-y plane, full azimuth (a recording turned about one axis).
inline std::vector<Vec3> near_planar(int n, double band_deg, std::uint64_t seed) {
  std::vector<Vec3> out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double zmax = std::sin(band_deg * std::numbers::pi / 180.0);
  for (int i = 0; i < n; ++i) {
    const double z = zmax * (2.0 * u(rng) - 1.0), phi = 2.0 * std::numbers::pi * u(rng);
    const double r = std::sqrt(1.0 - z * z);
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

// Uniform random directions within cap_deg of +z.
inline std::vector<Vec3> cap(int n, double cap_deg, std::uint64_t seed) {
  std::vector<Vec3> out;
  for (const Vec3& d : uniform_random_points(8 * n, seed)) {
    if (d.z() >= std::cos(cap_deg * std::numbers::pi / 180.0)) out.push_back(d);
    if (static_cast<int>(out.size()) == n) break;
  }
  return out;
}

}  // namespace helmcal::calibration::testing

#pragma once
// Test data: the paper's sensor (Table I constants) read at field directions over the sphere,
// with isotropic Gaussian noise per axis and per sample.
#include <random>
#include <vector>

#include "calibration/inverse_model.hpp"
#include "calibration/sample.hpp"
#include "calibration/sphere_points.hpp"

namespace helmcal::calibration::testing {

struct SimulationSpec {
  Constants truth = Constants::paper_table1();
  int points = 200;
  int samples_per_point = 4;
  double field_ut = 60.0;
  double noise_ut = 0.15;
  std::uint64_t seed = 7;
  bool with_applied = true;
  // Sensor -> fixture rotation: the sensor reads mounting^T b for the fixture-frame field b, and
  // the applied field the rows carry is b (identity: the frames agree).
  Eigen::Matrix3d mounting = Eigen::Matrix3d::Identity();
};

inline std::vector<Sample> simulate(const SimulationSpec& spec,
                                    const std::vector<Vec3>& directions) {
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> noise(0.0, spec.noise_ut);
  std::vector<Sample> out;
  long id = 0;
  for (const Vec3& d : directions) {
    const Vec3 field_ut = d * spec.field_ut;
    const Vec3 clean_ut = distort(spec.truth, spec.mounting.transpose() * d) * spec.field_ut;
    for (int k = 0; k < spec.samples_per_point; ++k) {
      Sample s;
      s.reading_ut = clean_ut + Vec3(noise(rng), noise(rng), noise(rng));
      s.point = id;
      if (spec.with_applied) s.applied_ut = field_ut;
      out.push_back(s);
    }
    ++id;
  }
  return out;
}

inline std::vector<Sample> simulate(const SimulationSpec& spec) {
  return simulate(spec, equal_area_points(spec.points));
}

}  // namespace helmcal::calibration::testing

#pragma once
// Combining the sweeps of several fixture orientations point by point (docs/calibration.md, "Joint fit over orientations").
//
// With the satellite turned by R_k and the coils commanding R_k b, the sensor sees b + R_k e,
// e = E - E_hat the residual field the reference's offset leaves. Averaging a point over the
// orientations leaves mean(R_k) e: diag(-1,1,1) e / 3 for the paper's three orientations, zero
// once the turn about x is added (the four R_k sum to zero). Pure maths.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "calibration/constants.hpp"
#include "calibration/sample.hpp"

namespace helmcal::calibration {

using Mat3 = Eigen::Matrix3d;

// All samples of one point in one orientation, in the sensor frame.
struct PointSamples {
  long point = -1;
  Vec3 target_ut = Vec3::Zero();          // b, the field meant in the sensor frame
  std::vector<Vec3> readings_ut;          // usable samples, in the order taken
};

// The mean of a point's usable samples (zero when it has none).
Vec3 mean_reading_ut(const PointSamples& point);

struct OrientationSweep {
  std::string orientation;                // "initial", "z180", ...
  Mat3 rotation = Mat3::Identity();       // R_k, sensor -> coil
  std::vector<PointSamples> points;
};

struct CombinedSample {
  long point = -1;
  Vec3 reading_ut = Vec3::Zero();
  Vec3 target_ut = Vec3::Zero();
};

// For every point present in all sweeps (in point order), and every sample index s that each
// sweep has for it, the mean over the sweeps of sample s. Keeping the sample index keeps the
// paper's "averaged over 4 samples" for the calibration that follows.
std::vector<CombinedSample> average_orientations(const std::vector<OrientationSweep>& sweeps);

// The combined samples as the fit takes them: the reading, its point, the target as the applied
// field (sensor frame).
std::vector<Sample> to_samples(const std::vector<CombinedSample>& rows);

// mean(R_k): the part of the residual field e that an average over these sweeps leaves behind.
Mat3 residual_factor(const std::vector<OrientationSweep>& sweeps);

// Points measured in some sweeps but not all, which an average has to leave out.
std::vector<long> points_missing_somewhere(const std::vector<OrientationSweep>& sweeps);

}  // namespace helmcal::calibration

// The Li & Griffiths (2004) ellipsoid baseline: exact on a sensor that is an ellipsoid, and on
// the paper's sensor (cubic terms) it leaves more error than the paper's model.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "calibration/calibrate.hpp"
#include "calibration/ellipsoid.hpp"
#include "calibration/sphere_points.hpp"
#include "common/error.hpp"
#include "simulated_data.hpp"

namespace helmcal::calibration {
namespace {

TEST(Ellipsoid, RecoversOffsetAndSymmetricSoftIronOfAnEllipsoidSensor) {
  Eigen::Matrix3d w;
  w << 1.08, 0.03, -0.02, 0.03, 0.95, 0.05, -0.02, 0.05, 1.12;
  const Vec3 offset(0.2, -0.35, 0.1);
  std::vector<Vec3> raw;
  for (const Vec3& b : equal_area_points(100)) raw.push_back(w.inverse() * b + offset);
  const EllipsoidFit fit = fit_ellipsoid(raw);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT((fit.offset - offset).norm(), 1e-9);
  EXPECT_LT((fit.matrix - w).norm(), 1e-9);
  for (const Vec3& x : raw) EXPECT_NEAR(apply_ellipsoid(fit, x).norm(), 1.0, 1e-9);
}

TEST(Ellipsoid, OnThePapersSensorLeavesModelErrorThePapersModelDoesNot) {
  // Without noise the paper's model is exact, so what the ellipsoid leaves is its model error:
  // the cubic terms of Table I (up to 0.008, ~0.5 uT at 60 uT) are beyond an ellipsoid.
  testing::SimulationSpec clean;
  clean.noise_ut = 0.0;
  const auto samples = testing::simulate(clean);
  const EllipsoidReport e = calibrate_ellipsoid(samples, CalibrationOptions{});
  const CalibrationReport scalar = calibrate(samples, CalibrationOptions{});
  EXPECT_GT(e.metrics.std_ut, 0.02);
  EXPECT_LT(scalar.after.std_ut, 1e-6);
  EXPECT_GT(e.metrics.rms_ut, 0.02);
  EXPECT_GT(e.metrics.heading_max_deg, 100.0 * scalar.heading_after->max_deg);
  // It is still a calibration: far better than the raw data.
  EXPECT_LT(e.metrics.std_ut, 0.02 * scalar.before.std_ut);
}

TEST(Ellipsoid, WithThePapersNoiseItsStdIsAboveThePapersModel) {
  const auto samples = testing::simulate(testing::SimulationSpec{});
  const EllipsoidReport e = calibrate_ellipsoid(samples, CalibrationOptions{});
  const CalibrationReport scalar = calibrate(samples, CalibrationOptions{});
  EXPECT_GT(e.metrics.std_ut, scalar.after.std_ut);
  EXPECT_GT(e.metrics.std_ut, scalar.noise_floor_ut);
}

TEST(Ellipsoid, TooFewPointsIsBadInput) {
  testing::SimulationSpec spec;
  spec.points = 12;
  EXPECT_THROW(calibrate_ellipsoid(testing::simulate(spec), CalibrationOptions{}), InputError);
}

}  // namespace
}  // namespace helmcal::calibration

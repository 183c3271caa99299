#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "calibration/calibrate.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/joint_fit.hpp"
#include "calibration/sphere_points.hpp"
#include "common/error.hpp"

namespace helmcal::calibration {
namespace {

const Vec3 kResidualFieldUt(0.9, -0.6, 0.5);  // what the reference's offset left behind

// The paper's campaign: 200 points in each of the orientations, 4 samples each, un-averaged.
std::vector<OrientedSample> campaign(const std::vector<Eigen::Matrix3d>& rotations,
                                     std::uint64_t seed,
                                     const Constants& truth = Constants::paper_table1()) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.15);
  std::vector<OrientedSample> out;
  long point = 0;
  for (const Eigen::Matrix3d& r : rotations)
    for (const Vec3& d : equal_area_points(200)) {
      const Vec3 target_ut = 60.0 * d;
      const Vec3 seen_ut = target_ut + r * kResidualFieldUt;
      const Vec3 clean_ut = 60.0 * distort(truth, seen_ut / 60.0);
      for (int k = 0; k < 4; ++k)
        out.push_back({clean_ut + Vec3(noise(rng), noise(rng), noise(rng)), target_ut, r, point});
      ++point;
    }
  return out;
}

const Eigen::Matrix3d kInitial = Eigen::Matrix3d::Identity();
const Eigen::Matrix3d kZ180 = Eigen::Vector3d(-1, -1, 1).asDiagonal();
const Eigen::Matrix3d kY180 = Eigen::Vector3d(-1, 1, -1).asDiagonal();

TEST(JointFit, RecoversResidualFieldAndSeparatesItFromOffsets) {
  const JointFitResult j = fit_joint(campaign({kInitial, kZ180, kY180}, 5), CalibrationOptions{});
  ASSERT_TRUE(j.fit.converged) << j.fit.stop_reason;
  EXPECT_EQ(j.samples_used, 2400);
  for (int a = 0; a < 3; ++a) {
    EXPECT_GT(j.residual_sigma_ut(a), 0.0);
    EXPECT_LT(j.residual_sigma_ut(a), 0.1);  // well below the 0.5-0.9 uT it must resolve
    EXPECT_LT(std::abs(j.residual_field_ut(a) - kResidualFieldUt(a)), 3.0 * j.residual_sigma_ut(a))
        << "axis " << a << ": " << j.residual_field_ut(a);
  }
  const ParameterVector truth = Constants::paper_table1().to_vector();
  const ParameterVector found = j.fit.constants.to_vector(), sigma = j.fit.sigma.to_vector();
  for (int i = 0; i < kParameterCount; ++i)
    EXPECT_LT(std::abs(found(i) - truth(i)), 3.0 * sigma(i)) << parameter_name(i);
}

TEST(JointFit, AveragingThePositionsLeavesATermInTheOffsetsTheJointFitDoesNot) {
  // The paper's route: average the three positions per point, then fit. diag(-1,1,1) e / 3 stays
  // in the data, so A comes out shifted by it, many sigma away for this e.
  const auto rows = campaign({kInitial, kZ180, kY180}, 6);
  std::vector<Sample> averaged;
  for (const OrientedSample& s : rows) averaged.push_back({s.reading_ut, s.point % 200, s.applied_ut, false});
  const CalibrationReport paper = calibrate(averaged, CalibrationOptions{});
  const JointFitResult joint = fit_joint(rows, CalibrationOptions{});
  const double true_ax = Constants::paper_table1().A.x();
  const double paper_error = std::abs(paper.fit.constants.A.x() - true_ax);
  const double joint_error = std::abs(joint.fit.constants.A.x() - true_ax);
  EXPECT_GT(paper_error, 5.0 * paper.fit.sigma.A.x());
  EXPECT_LT(joint_error, 3.0 * joint.fit.sigma.A.x());
}

// A hard-iron offset of twice the field (a sensor beside the battery): from the identity start
// the joint fit fell to the trivial minimum (every B near 0); from the closed-form start it
// recovers the constants and e as with the paper's small offsets.
TEST(JointFit, ALargeHardIronOffsetDoesNotCollapseIt) {
  Constants truth = Constants::paper_table1();
  truth.A = 2.0 * Vec3(0.6, -0.48, 0.64);  // |A| = 2 fields
  const JointFitResult j = fit_joint(campaign({kInitial, kZ180, kY180}, 8, truth), CalibrationOptions{});
  ASSERT_TRUE(j.fit.converged) << j.fit.stop_reason;
  EXPECT_NE(j.fit.start_method, "identity");
  EXPECT_NEAR((j.fit.start_centre - distort(truth, Vec3::Zero())).norm(), 0.0, 0.05)
      << "the start's centre is the raw reading of a zero field";
  const ParameterVector want = truth.to_vector();
  const ParameterVector found = j.fit.constants.to_vector(), sigma = j.fit.sigma.to_vector();
  for (int a = 0; a < 3; ++a) EXPECT_GT(j.fit.constants.B(a), 0.5) << "collapsed: B" << a;
  for (int i = 0; i < kParameterCount; ++i)
    EXPECT_LT(std::abs(found(i) - want(i)), 4.0 * sigma(i)) << parameter_name(i);
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::abs(j.residual_field_ut(a) - kResidualFieldUt(a)), 4.0 * j.residual_sigma_ut(a))
        << "axis " << a << ": " << j.residual_field_ut(a);
}

TEST(JointFit, OneOrientationCannotSeparateTheResidualField) {
  EXPECT_THROW(fit_joint(campaign({kInitial}, 7), CalibrationOptions{}), InputError);
  EXPECT_THROW(fit_joint({}, CalibrationOptions{}), InputError);
}

}  // namespace
}  // namespace helmcal::calibration

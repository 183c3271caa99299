// 5-fold cross-validation by point: held-out residual beside the in-sample one, and the overfit
// rule of calibration/cross_validation.hpp.
#include <gtest/gtest.h>

#include <cmath>

#include "calibration/cross_validation.hpp"
#include "calibration/preprocess.hpp"
#include "calibration/rotation.hpp"
#include "simulated_data.hpp"

namespace helmcal::calibration {
namespace {

PreparedData paper_points(int points, std::uint64_t seed) {
  testing::SimulationSpec spec;
  spec.points = points;
  spec.seed = seed;
  spec.mounting = rotation_exp(Vec3(1.0, 2.0, 3.0).normalized() * 0.03);  // ~1.7 deg
  return prepare(testing::simulate(spec), spec.field_ut, 1);
}

std::vector<VectorPoint> vector_points(const PreparedData& data) {
  std::vector<VectorPoint> out;
  for (std::size_t i = 0; i < data.raw.size(); ++i) out.push_back({data.raw[i], *data.applied[i]});
  return out;
}

TEST(CrossValidationRule, ExpectedInflationAndLimitFollowTheStatedFormula) {
  // m = 200, p = 12: sqrt((1 + 12/160) * 200/188) and a 3/sqrt(200) tolerance.
  const CrossValidation cv = judge_cross_validation(1.0, 1.05, 200, 12);
  EXPECT_NEAR(cv.expected_ratio, std::sqrt((1.0 + 12.0 / 160.0) * 200.0 / 188.0), 1e-12);
  EXPECT_NEAR(cv.limit_ratio, cv.expected_ratio * (1.0 + 3.0 / std::sqrt(200.0)), 1e-12);
  EXPECT_NEAR(cv.ratio, 1.05, 1e-12);
  EXPECT_FALSE(cv.overfit);
  EXPECT_TRUE(judge_cross_validation(1.0, 1.5, 200, 12).overfit);
  EXPECT_TRUE(judge_cross_validation(0.0, 0.1, 200, 12).overfit);
}

TEST(CrossValidation, ScalarFitOnNoisyPointsGeneralisesAsItsStatisticsAllow) {
  const PreparedData data = paper_points(200, 7);
  CalibrationOptions options;
  const CrossValidation cv = cross_validate_scalar(data.raw, options);
  EXPECT_EQ(cv.folds_used, 5);
  EXPECT_EQ(cv.residuals, 200);
  EXPECT_GT(cv.held_out_rms_ut, cv.in_sample_rms_ut);  // unseen points are predicted worse
  EXPECT_FALSE(cv.overfit) << cv.ratio << " > " << cv.limit_ratio;
  // Deterministic folds: the same data give the same numbers.
  const CrossValidation again = cross_validate_scalar(data.raw, options);
  EXPECT_EQ(again.held_out_rms_ut, cv.held_out_rms_ut);
}

TEST(CrossValidation, TooFewPointsForTwelveConstantsIsFlagged) {
  // 16 points: each fold trains on 12 or 13, so the constants follow the noise of the points.
  const PreparedData data = paper_points(16, 3);
  const CrossValidation cv = cross_validate_scalar(data.raw, CalibrationOptions{});
  EXPECT_TRUE(cv.overfit) << cv.ratio << " <= " << cv.limit_ratio;
}

TEST(CrossValidation, VectorAndEllipsoidMethodsAreCrossValidatedToo) {
  const PreparedData data = paper_points(200, 11);
  const CrossValidation vec = cross_validate_vector(vector_points(data), VectorFitSettings{}, 60.0);
  EXPECT_EQ(vec.parameters, 15);
  EXPECT_EQ(vec.residuals, 600);
  EXPECT_FALSE(vec.overfit) << vec.ratio << " > " << vec.limit_ratio;
  const CrossValidation ell = cross_validate_ellipsoid(data.raw, 60.0);
  const CrossValidation sca = cross_validate_scalar(data.raw, CalibrationOptions{});
  EXPECT_EQ(ell.folds_used, 5);
  // The ellipsoid has no cubic term: on the paper's sensor its residual is model error, larger
  // than the paper's model's, and it generalises (not an overfit).
  EXPECT_GT(ell.in_sample_rms_ut, sca.in_sample_rms_ut);
  EXPECT_FALSE(ell.overfit) << ell.ratio << " > " << ell.limit_ratio;
}

}  // namespace
}  // namespace helmcal::calibration

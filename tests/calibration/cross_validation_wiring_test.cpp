// The calibrate paths fill in each method's cross-validation (on the averaged points), and a
// flagged fit is a warning: it adds no rejection reason of its own (docs/calibration.md).
#include <gtest/gtest.h>

#include "calibration/calibrate.hpp"
#include "calibration/cross_validation.hpp"
#include "calibration/ellipsoid.hpp"
#include "calibration/preprocess.hpp"
#include "calibration/vector_calibration.hpp"
#include "simulated_data.hpp"

namespace helmcal::calibration {
namespace {

std::vector<Sample> paper_samples(int points, std::uint64_t seed) {
  testing::SimulationSpec spec;
  spec.points = points;
  spec.seed = seed;
  return testing::simulate(spec);
}

CalibrationOptions options_for(std::uint64_t seed) {
  CalibrationOptions options;
  options.seed = seed;
  return options;
}

TEST(CrossValidationWiring, ScalarCalibrateCarriesTheCrossValidationOfItsPoints) {
  const auto samples = paper_samples(200, 5);
  const CalibrationOptions options = options_for(1);
  const CalibrationReport r = calibrate(samples, options);
  ASSERT_TRUE(r.cross_validation);
  // Run on the averaged points (200 of them), not the 800 rows.
  EXPECT_EQ(r.cross_validation->residuals, r.points);
  EXPECT_EQ(r.cross_validation->folds_used, kCrossValidationFolds);
  const PreparedData data = prepare(samples, options.field_ut, options.seed);
  EXPECT_EQ(r.cross_validation->held_out_rms_ut,
            cross_validate_scalar(data.raw, options).held_out_rms_ut);
  EXPECT_FALSE(r.cross_validation->overfit);
}

TEST(CrossValidationWiring, VectorAndEllipsoidCalibrateCarryTheirOwn) {
  const auto samples = paper_samples(200, 9);
  const CalibrationOptions options = options_for(1);
  const VectorReport v = calibrate_vector(samples, options);
  ASSERT_TRUE(v.cross_validation);
  EXPECT_EQ(v.cross_validation->parameters, kParameterCount + 3);
  EXPECT_EQ(v.cross_validation->residuals, 3 * 200);
  const EllipsoidReport e = calibrate_ellipsoid(samples, options);
  ASSERT_TRUE(e.cross_validation);
  EXPECT_EQ(e.cross_validation->parameters, 9);
  EXPECT_EQ(e.cross_validation->folds_used, kCrossValidationFolds);
}

TEST(CrossValidationWiring, AFlaggedFitWarnsButAddsNoRejectionReason) {
  // 16 points: each fold trains on 12 or 13, so the constants follow the points' noise.
  const CalibrationReport r = calibrate(paper_samples(16, 3), options_for(1));
  ASSERT_TRUE(r.cross_validation);
  ASSERT_TRUE(r.cross_validation->overfit) << r.cross_validation->ratio;
  const std::string warning = cross_validation_reason("scalar", *r.cross_validation);
  for (const std::string& reason : r.verdict.reasons) EXPECT_NE(reason, warning);
  EXPECT_NE(warning.find("scalar"), std::string::npos);
  EXPECT_NE(warning.find("held-out rms"), std::string::npos);
}

}  // namespace
}  // namespace helmcal::calibration

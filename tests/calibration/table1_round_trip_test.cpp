// The paper's experiment, simulated: Table I sensor, 200 equal-area points at 60 uT, 0.15 uT
// noise per axis, 4 samples per point.
#include <gtest/gtest.h>

#include <cmath>

#include "calibration/calibrate.hpp"
#include "simulated_data.hpp"

namespace helmcal::calibration {
namespace {

TEST(Table1RoundTrip, RecoversEveryConstantWithinThreeSigma) {
  const testing::SimulationSpec spec;
  const CalibrationReport r = calibrate(testing::simulate(spec), CalibrationOptions{});
  ASSERT_TRUE(r.fit.converged) << r.fit.stop_reason;
  const ParameterVector truth = spec.truth.to_vector();
  const ParameterVector found = r.fit.constants.to_vector();
  const ParameterVector sigma = r.fit.sigma.to_vector();
  for (int i = 0; i < kParameterCount; ++i) {
    EXPECT_GT(sigma(i), 0.0) << parameter_name(i);
    EXPECT_LT(std::abs(found(i) - truth(i)), 3.0 * sigma(i))
        << parameter_name(i) << ": found " << found(i) << " truth " << truth(i) << " sigma "
        << sigma(i);
  }
  EXPECT_TRUE(r.verdict.accepted);
  EXPECT_EQ(r.points, 200);
  EXPECT_EQ(r.samples_used, 800);
}

// The paper: "varies from -0.4267 to 0.4780 ... peak-to-peak 54.279 uT", std 15.342 uT. The
// simulated Table I sensor reproduces the p-p and std within 0.5 %, but its extremes come out as
// -0.4753 and +0.4284: the paper's pair with the signs swapped. With B > 1 in the inverse model
// the raw sphere is smaller than the field (radius ~1/B = 0.93), so delta = T - 1 reaches further
// below zero than above; the paper's figures match delta = 1 - T. We test the quantities the
// paper's text and Table I agree on, and the extremes in the sign that Table I implies.
TEST(Table1RoundTrip, UncalibratedFiguresMatchThePaper) {
  const CalibrationReport r = calibrate(testing::simulate({}), CalibrationOptions{});
  EXPECT_NEAR(r.before.pp_ut, 54.279, 0.02 * 54.279);
  EXPECT_NEAR(r.before.std_ut, 15.342, 0.02 * 15.342);
  EXPECT_NEAR(-r.before.delta_min, 0.4780, 0.02 * 0.4780);
  EXPECT_NEAR(-r.before.delta_max, -0.4267, 0.02 * 0.4267);
}

TEST(Table1RoundTrip, CalibratedStdSitsOnTheNoiseFloor) {
  // One draw's std of 200 residuals scatters by 1/sqrt(2n) = 5 %, so average over draws: the
  // mean ratio then has a spread of ~1 % and must land within 5 % of 1.
  double sum = 0.0;
  const int draws = 20;
  for (int i = 0; i < draws; ++i) {
    testing::SimulationSpec spec;
    spec.seed = 100 + i;
    const CalibrationReport r = calibrate(testing::simulate(spec), CalibrationOptions{});
    EXPECT_EQ(r.noise_source, "repeats");
    EXPECT_NEAR(r.noise_sigma_ut, 0.15, 0.015);
    sum += r.residual_to_floor;
  }
  EXPECT_NEAR(sum / draws, 1.0, 0.05);
}

TEST(Table1RoundTrip, FloorUsesTheGivenOrDatasheetNoiseWithoutRepeats) {
  testing::SimulationSpec spec;
  spec.samples_per_point = 1;
  const auto samples = testing::simulate(spec);
  const CalibrationReport datasheet = calibrate(samples, CalibrationOptions{});
  EXPECT_EQ(datasheet.noise_source, "datasheet");
  EXPECT_DOUBLE_EQ(datasheet.noise_sigma_ut, 0.15);
  CalibrationOptions given;
  given.noise_ut = 0.3;
  const CalibrationReport option = calibrate(samples, given);
  EXPECT_EQ(option.noise_source, "option");
  EXPECT_NEAR(option.noise_floor_ut, 2.0 * datasheet.noise_floor_ut, 1e-12);
  // One sample per point: the floor is twice that of 4 averaged samples (sqrt 4).
  EXPECT_NEAR(datasheet.noise_floor_ut, 0.157, 0.01);
}

}  // namespace
}  // namespace helmcal::calibration

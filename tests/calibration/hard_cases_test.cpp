// Hard cases from the model with known truth: each either recovers the truth within its reported
// sigma or is refused with the right first reason.
#include <gtest/gtest.h>

#include <string>

#include "calibration/calibrate.hpp"
#include "calibration/ellipsoid.hpp"
#include "hard_cases.hpp"

namespace helmcal::calibration {
namespace {

constexpr double kField = 60.0;
constexpr double kNoise = 0.15;
// Per constant, 12 constants x 5 seeds x several cases: 4 sigma keeps a chance failure of an
// honest fit below 1 in 200 runs of the suite, and a collapse or a wrong start misses by far more.
constexpr double kSigmas = 4.0;

// The largest |fit - truth| / sigma over the 12 constants.
double worst_z(const CalibrationReport& r, const Constants& truth) {
  const ParameterVector d = r.fit.constants.to_vector() - truth.to_vector();
  return d.cwiseQuotient(r.fit.sigma.to_vector()).cwiseAbs().maxCoeff();
}

std::string describe(const CalibrationReport& r) {
  std::string s = r.verdict.accepted ? "accepted" : "rejected";
  for (const auto& reason : r.verdict.reasons) s += "\n  " + reason;
  return s;
}

class LargeOffsets : public ::testing::TestWithParam<double> {};

TEST_P(LargeOffsets, AreRecoveredWithinSigmaOnEverySeed) {
  const double offset = GetParam();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Constants truth = testing::random_sensor(100 + seed, offset);
    const auto samples = testing::readings(truth, uniform_random_points(400, seed), kField, kNoise, seed);
    CalibrationOptions options;
    options.noise_ut = kNoise;
    const CalibrationReport r = calibrate(samples, options);
    EXPECT_TRUE(r.verdict.accepted) << "offset " << offset << " F, seed " << seed << ": " << describe(r);
    EXPECT_GT(r.fit.constants.B.minCoeff(), 0.5) << "collapsed";
    EXPECT_LT(worst_z(r, truth), kSigmas) << "offset " << offset << " F, seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(HardCases, LargeOffsets, ::testing::Values(0.0, 0.5, 0.8, 1.0, 1.5, 2.0, 3.0));

TEST(HardCases, SgdStartsFromTheClosedFormAndDoesNotCollapseEither) {
  const Constants truth = testing::random_sensor(7, 2.0);
  const auto samples = testing::readings(truth, uniform_random_points(400, 7), kField, kNoise, 7);
  CalibrationOptions options;
  options.solver = "sgd";
  options.noise_ut = kNoise;
  const CalibrationReport r = calibrate(samples, options);
  EXPECT_GT(r.fit.constants.B.minCoeff(), 0.5) << describe(r);
  EXPECT_EQ(r.fit.start_method.empty(), false);
  EXPECT_LT(worst_z(r, truth), kSigmas) << describe(r);
}

// A 20 000-row stream of a slow free rotation, one sample a row, no point ids: the noise floor
// comes from the stream's second differences and the fit lands on it.
TEST(HardCases, ASlowRotationStreamGetsItsNoiseFromTheDataAndRecoversTheTruth) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Constants truth = testing::random_sensor(200 + seed, 1.0 + seed * 0.5);
    const auto samples = testing::readings(truth, testing::slow_rotation(20000), kField, kNoise, seed);
    const CalibrationReport r = calibrate(samples, CalibrationOptions{});
    EXPECT_EQ(r.noise_source, "stream");
    EXPECT_NEAR(r.noise_sigma_ut, kNoise, 0.1 * kNoise);
    EXPECT_TRUE(r.verdict.accepted) << describe(r);
    EXPECT_NEAR(r.residual_to_floor, 1.0, 0.1);
    EXPECT_LT(worst_z(r, truth), kSigmas) << "seed " << seed;
  }
}

TEST(HardCases, ANearPlanarRecordingIsRefusedForCoverageFirst) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Constants truth = testing::random_sensor(300 + seed, 1.0);
    const auto samples = testing::readings(truth, testing::near_planar(2000, 5.0, seed), kField, kNoise, seed);
    const CalibrationReport r = calibrate(samples, CalibrationOptions{});
    ASSERT_FALSE(r.verdict.accepted);
    EXPECT_NE(r.verdict.reasons.front().find("do not cover the sphere"), std::string::npos) << describe(r);
  }
}

TEST(HardCases, ASixtyDegreeCapIsRefusedForCoverageFirst) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Constants truth = testing::random_sensor(400 + seed, 1.5);
    const auto samples = testing::readings(truth, testing::cap(800, 60.0, seed), kField, kNoise, seed);
    const CalibrationReport r = calibrate(samples, CalibrationOptions{});
    ASSERT_FALSE(r.verdict.accepted);
    EXPECT_NE(r.verdict.reasons.front().find("do not cover the sphere"), std::string::npos) << describe(r);
  }
}

// The coverage of a recording without applied fields is seen from the fitted centre: an offset of
// two fields leaves every raw direction within a cone, yet the recording covers the sphere.
TEST(HardCases, CoverageIsSeenFromTheFittedCentreNotFromZero) {
  const Constants truth = testing::random_sensor(11, 2.0);
  const auto samples = testing::readings(truth, uniform_random_points(400, 11), kField, kNoise, 11);
  std::vector<Vec3> raw;
  for (const Sample& s : samples) raw.push_back(s.reading_ut);
  EXPECT_FALSE(coverage_problem(coverage(raw)).empty());  // what the raw directions looked like
  const CalibrationReport r = calibrate(samples, CalibrationOptions{});
  EXPECT_LT(r.coverage.largest_empty_cap_deg, 20.0);
  EXPECT_TRUE(coverage_problem(r.coverage).empty());
}

// The paper's model holds the ellipsoid's degrees of freedom (C = 0), so on data an ellipsoid
// can fit, its |B| spread is at or below the ellipsoid's.
TEST(HardCases, TheScalarSpreadIsAtOrBelowTheEllipsoids) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Constants truth = testing::random_sensor(500 + seed, 0.3 * seed, 0.8, 1.25, 5.0, 0.0);
    const auto samples = testing::readings(truth, uniform_random_points(400, seed), kField, kNoise, seed);
    CalibrationOptions options;
    const CalibrationReport scalar = calibrate(samples, options);
    const EllipsoidReport ellipsoid = calibrate_ellipsoid(samples, options);
    EXPECT_LE(scalar.after.std_ut, ellipsoid.metrics.std_ut * (1.0 + 1e-9))
        << "seed " << seed << ": scalar " << scalar.after.std_ut << " ellipsoid " << ellipsoid.metrics.std_ut;
  }
}

}  // namespace
}  // namespace helmcal::calibration

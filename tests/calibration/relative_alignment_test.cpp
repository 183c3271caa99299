// Relative alignment of two magnetometers calibrated in the same sweep: each sensor's own vector
// fit, then R_ab = R_a^T R_b. Two sensors with their own constants and mountings (1.0 deg about x
// and -2.5 deg about y) read the same applied fields; R_ab must come back within 0.05 deg and its
// propagated sigma must be honest over noise draws.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "calibration/relative_alignment.hpp"
#include "calibration/rotation.hpp"
#include "calibration/vector_calibration.hpp"
#include "calibration/vector_fit.hpp"
#include "simulated_data.hpp"

// A namespace of its own: the test target is one translation unit (unity build).
namespace helmcal::calibration::relative_alignment_test {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kFieldUt = 60.0;

Eigen::Matrix3d mounting_a() { return rotation_exp(Vec3(1.0, 0.0, 0.0) * (1.0 / kDeg)); }
Eigen::Matrix3d mounting_b() { return rotation_exp(Vec3(0.0, 1.0, 0.0) * (-2.5 / kDeg)); }

// A second sensor unlike the paper's: other offsets, scales and non-orthogonality.
Constants constants_b() {
  Constants k = Constants::paper_table1();
  k.C = Vec3(0.0010, 0.0030, 0.0040);
  k.B = Vec3(0.9810, 1.0420, 0.9650);
  k.A = Vec3(0.1200, -0.2500, 0.0800);
  k.O_yx = -0.0310;
  k.O_zy = 0.0240;
  k.O_zx = 0.0090;
  return k;
}

testing::SimulationSpec spec(const Constants& truth, const Eigen::Matrix3d& mounting, std::uint64_t seed) {
  testing::SimulationSpec s;
  s.truth = truth;
  s.mounting = mounting;
  s.seed = seed;
  s.field_ut = kFieldUt;
  s.noise_ut = 0.15;
  return s;
}

// The fitted sensor's corrected field per point (fixture frame, uT), in point-id order.
std::vector<Vec3> corrected_per_point_ut(const std::vector<Sample>& samples, const VectorReport& v) {
  std::map<long, std::pair<Vec3, int>> sums;
  for (const Sample& s : samples) {
    auto& entry = sums.try_emplace(s.point, Vec3::Zero(), 0).first->second;
    entry.first += s.reading_ut;
    ++entry.second;
  }
  std::vector<Vec3> raw_ut;
  for (const auto& item : sums) raw_ut.push_back(item.second.first / static_cast<double>(item.second.second));
  return corrected_fixture_ut(v, raw_ut, kFieldUt);
}

struct Draw {
  RelativeAlignment pair;
  bool converged = false;
};

// Both sensors read the same applied fields (same directions, same order), each with its own noise.
Draw fit_pair(std::uint64_t seed) {
  const auto samples_a = testing::simulate(spec(Constants::paper_table1(), mounting_a(), seed));
  const auto samples_b = testing::simulate(spec(constants_b(), mounting_b(), seed + 100000));
  const VectorReport va = calibrate_vector(samples_a, CalibrationOptions{});
  const VectorReport vb = calibrate_vector(samples_b, CalibrationOptions{});
  const AlignmentSensor a{"adcs", va.rotation, va.rotation_covariance_rad2,
                          corrected_per_point_ut(samples_a, va)};
  const AlignmentSensor b{"payload", vb.rotation, vb.rotation_covariance_rad2,
                          corrected_per_point_ut(samples_b, vb)};
  return {relative_alignment(a, b), va.fit.converged && vb.fit.converged};
}

Eigen::Matrix3d truth_ab() { return mounting_a().transpose() * mounting_b(); }

// The small rotation about a's axes that takes the truth to the estimate (what cov_ab describes).
Vec3 error_rad(const Eigen::Matrix3d& found) { return rotation_log(found * truth_ab().transpose()); }

TEST(RelativeAlignment, RecoversTheRotationBetweenTwoSensorsWithinFiveHundredthsOfADegree) {
  const Draw d = fit_pair(41);
  ASSERT_TRUE(d.converged);
  EXPECT_EQ(d.pair.sensor_a, "adcs");
  EXPECT_EQ(d.pair.sensor_b, "payload");
  EXPECT_LT(error_rad(d.pair.rotation).norm() * kDeg, 0.05);
  // 1.0 deg about x and -2.5 deg about y compose to about 2.69 deg.
  EXPECT_NEAR(d.pair.angle_deg, rotation_log(truth_ab()).norm() * kDeg, 0.05);
  EXPECT_GT(d.pair.axis.dot(rotation_log(truth_ab()).normalized()), 0.99);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(d.pair.sigma_deg(i), 0.0);
    EXPECT_LT(d.pair.sigma_deg(i), 0.05);
  }
  // Corrected to the fixture, both sensors see the same field up to their noise.
  ASSERT_EQ(d.pair.residual.per_point_ut.size(), 200u);
  EXPECT_LT(d.pair.residual.rms_ut, 0.3);
}

// Over 40 draws, the error about each of a's axes divided by its sigma: rms near 1 when the sigma
// is honest (0.98 here; 0.99 over 300 draws). A sigma from one sensor's covariance only gives 1.34,
// too close to the bound to be caught here: SigmaIsAboutTheFirstSensorsAxes checks the sum.
TEST(RelativeAlignment, SigmaMatchesTheErrorOverNoiseDraws) {
  const int draws = 40;
  double sq = 0.0;
  Vec3 sq_axis = Vec3::Zero();
  for (int s = 0; s < draws; ++s) {
    const Draw d = fit_pair(700 + s);
    ASSERT_TRUE(d.converged) << "draw " << s;
    const Vec3 z = error_rad(d.pair.rotation).cwiseQuotient(d.pair.sigma_deg / kDeg);
    sq += z.squaredNorm();
    sq_axis += z.cwiseProduct(z);
  }
  const double rms = std::sqrt(sq / (3.0 * draws));
  EXPECT_GT(rms, 0.7);
  EXPECT_LT(rms, 1.4);
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::sqrt(sq_axis(i) / draws), 1.8) << "axis " << i;
}

TEST(RelativeAlignment, IdenticalRotationsGiveAngleZero) {
  const Eigen::Matrix3d r = rotation_exp(Vec3(0.3, -1.1, 0.4));
  const Eigen::Matrix3d c = Vec3(1e-8, 4e-8, 9e-8).asDiagonal();
  const RelativeAlignment p = relative_alignment({"a", r, c, {}}, {"b", r, c, {}});
  EXPECT_NEAR((p.rotation - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
  EXPECT_NEAR(p.angle_deg, 0.0, 1e-12);
  EXPECT_NEAR(p.axis.norm(), 0.0, 1e-12);
  EXPECT_TRUE(p.residual.per_point_ut.empty());
  EXPECT_GT(p.sigma_deg.minCoeff(), 0.0);
}

// The covariance is carried into a's axes: a turned 90 deg about z swaps the fixture's x and y.
TEST(RelativeAlignment, SigmaIsAboutTheFirstSensorsAxes) {
  const Eigen::Matrix3d a = rotation_exp(Vec3(0.0, 0.0, std::numbers::pi / 2.0));
  const Eigen::Matrix3d ca = Vec3(1e-6, 0.0, 5e-6).asDiagonal();  // fixture x and z
  const Eigen::Matrix3d cb = Vec3(0.0, 0.0, 4e-6).asDiagonal();   // fixture z only
  const RelativeAlignment p =
      relative_alignment({"a", a, ca, {}}, {"b", Eigen::Matrix3d::Identity(), cb, {}});
  EXPECT_NEAR(p.sigma_deg(0), 0.0, 1e-9);             // a's x is the fixture's y
  EXPECT_NEAR(p.sigma_deg(1), 1e-3 * kDeg, 1e-9);     // a's y is the fixture's -x
  EXPECT_NEAR(p.sigma_deg(2), 3e-3 * kDeg, 1e-9);     // both add on z: sqrt(5e-6 + 4e-6)
  EXPECT_NEAR(p.angle_deg, 90.0, 1e-9);
  EXPECT_NEAR(p.axis.z(), -1.0, 1e-12);               // b -> a turns back
}

// (An Eigen matrix written {} is not initialised: the tests spell every matrix out.)
const Eigen::Matrix3d kNoCovariance = Eigen::Matrix3d::Zero();

TEST(RelativeAlignment, EveryPairInInputOrder) {
  const std::vector<AlignmentSensor> s = {{"x", mounting_a(), kNoCovariance, {}},
                                          {"y", mounting_b(), kNoCovariance, {}},
                                          {"z", Eigen::Matrix3d::Identity(), kNoCovariance, {}}};
  const auto pairs = relative_alignments(s);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].sensor_a + pairs[0].sensor_b, "xy");
  EXPECT_EQ(pairs[1].sensor_a + pairs[1].sensor_b, "xz");
  EXPECT_EQ(pairs[2].sensor_a + pairs[2].sensor_b, "yz");
  EXPECT_NEAR((pairs[0].rotation - truth_ab()).norm(), 0.0, 1e-15);
}

TEST(RelativeAlignment, ResidualStatsArePerPointDistances) {
  const std::vector<Vec3> a = {Vec3(10, 0, 0), Vec3(0, 5, 0), Vec3(1, 2, 3)};
  const std::vector<Vec3> b = {Vec3(13, 4, 0), Vec3(0, 5, 0), Vec3(1, 2, 4)};
  const PairResidual r = pair_residual(a, b);
  ASSERT_EQ(r.per_point_ut.size(), 3u);
  EXPECT_DOUBLE_EQ(r.per_point_ut[0], 5.0);
  EXPECT_DOUBLE_EQ(r.per_point_ut[1], 0.0);
  EXPECT_DOUBLE_EQ(r.per_point_ut[2], 1.0);
  EXPECT_DOUBLE_EQ(r.max_ut, 5.0);
  EXPECT_NEAR(r.rms_ut, std::sqrt(26.0 / 3.0), 1e-14);
  EXPECT_THROW(pair_residual(a, {Vec3::Zero()}), std::invalid_argument);
  const Eigen::Matrix3d i = Eigen::Matrix3d::Identity();
  EXPECT_THROW(relative_alignment({"a", i, kNoCovariance, a}, {"b", i, kNoCovariance, {Vec3::Zero()}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace helmcal::calibration::relative_alignment_test

// The vector method: b_fixture = R . g(raw). On the vector method's data set (Table I sensor mounted
// 1.7 deg off about an oblique axis, 0.15 uT noise, 200 points x 4 samples) it must find the
// rotation, say honestly how well, and remove the heading error the scalar fit cannot see.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "calibration/calibrate.hpp"
#include "calibration/heading.hpp"
#include "calibration/vector_fit.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/rotation.hpp"
#include "calibration/sphere_points.hpp"
#include "calibration/vector_calibration.hpp"
#include "common/error.hpp"
#include "simulated_data.hpp"

namespace helmcal::calibration {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// 1.7 deg about an axis that is none of the sensor's: every axis pair is misaligned.
Eigen::Matrix3d oblique_mounting() {
  return rotation_exp(Vec3(1.0, 2.0, 3.0).normalized() * (1.7 / kDeg));
}

testing::SimulationSpec mounted_spec(std::uint64_t seed) {
  testing::SimulationSpec spec;
  spec.mounting = oblique_mounting();
  spec.seed = seed;
  return spec;
}

// The rotation that takes the truth to the estimate, as a rotation vector in degrees.
Vec3 rotation_error_deg(const Eigen::Matrix3d& found, const Eigen::Matrix3d& truth) {
  return rotation_log(found * truth.transpose()) * kDeg;
}

TEST(Rotation, ExpAndLogAreInversesAndTheLeftJacobianIsTheDerivative) {
  for (const Vec3& w : {Vec3(0.3, -0.2, 0.1), Vec3(1e-8, 0.0, 2e-8), Vec3(0.0, 3.0, 0.1)}) {
    const Eigen::Matrix3d r = rotation_exp(w);
    EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
    EXPECT_NEAR((rotation_log(r) - w).norm(), 0.0, 1e-9) << w.transpose();
    // exp(w + h dw) ~ exp(h J_l dw) exp(w): compare the two by finite differences.
    const Vec3 dw(0.2, 0.5, -0.4);
    const double h = 1e-6;
    const Eigen::Matrix3d moved = rotation_exp(w + h * dw) * r.transpose();
    EXPECT_NEAR((rotation_log(moved) / h - left_jacobian(w) * dw).norm(), 0.0, 1e-5);
  }
}

TEST(VectorFit, RecoversAnObliqueMountingRotationWithinFiveHundredthsOfADegree) {
  const auto samples = testing::simulate(mounted_spec(21));
  const VectorReport v = calibrate_vector(samples, CalibrationOptions{});
  ASSERT_TRUE(v.fit.converged) << v.fit.stop_reason;
  EXPECT_LT(rotation_error_deg(v.rotation, oblique_mounting()).norm(), 0.05);
  EXPECT_NEAR(v.rotation_angle_deg, 1.7, 0.05);
  EXPECT_GT(v.rotation_axis.dot(Vec3(1.0, 2.0, 3.0).normalized()), 0.99);
  const ParameterVector truth = Constants::paper_table1().to_vector();
  const ParameterVector found = v.fit.constants.to_vector(), sigma = v.fit.sigma.to_vector();
  for (int i = 0; i < kParameterCount; ++i)
    EXPECT_LT(std::abs(found(i) - truth(i)), 4.0 * sigma(i)) << parameter_name(i);
  EXPECT_TRUE(v.verdict.accepted) << (v.verdict.reasons.empty() ? "" : v.verdict.reasons[0]);
  // Noise alone: the rms vector error sits on its floor.
  EXPECT_GT(v.metrics.rms_ut / v.noise_floor_ut, 0.85);
  EXPECT_LT(v.metrics.rms_ut / v.noise_floor_ut, 1.15);
}

TEST(VectorFit, RemovesTheHeadingErrorTheScalarFitLeaves) {
  const auto samples = testing::simulate(mounted_spec(22));
  const VectorReport v = calibrate_vector(samples, CalibrationOptions{});
  const CalibrationReport scalar = calibrate(samples, CalibrationOptions{});
  ASSERT_TRUE(scalar.heading_after.has_value());
  EXPECT_LT(v.metrics.heading_max_deg, 0.35);
  // The scalar fit sees only |b|: the 1.7 deg mounting stays in the heading, up to ~3 deg.
  EXPECT_GT(scalar.heading_after->max_deg, 2.0);
  EXPECT_GT(scalar.heading_after->max_deg, 6.0 * v.metrics.heading_max_deg);
}

// The worst heading error the truth itself (true constants and rotation, no fit) shows on the
// noisy points of a draw: what the noise alone leaves, the floor under any fit's worst heading.
double truth_worst_heading_deg(const std::vector<Sample>& samples) {
  std::map<long, std::pair<Vec3, int>> sums;
  std::map<long, Vec3> applied;
  for (const Sample& s : samples) {
    auto [it, fresh] = sums.try_emplace(s.point, Vec3::Zero(), 0);
    it->second.first += s.reading_ut / 60.0;
    ++it->second.second;
    applied[s.point] = *s.applied_ut / 60.0;
  }
  std::vector<Vec3> corrected, truth;
  for (const auto& [id, sum] : sums) {
    corrected.push_back(apply_vector(Constants::paper_table1(), oblique_mounting(),
                                     sum.first / static_cast<double>(sum.second)));
    truth.push_back(applied[id]);
  }
  return heading_error(corrected, truth)->max_deg;
}

// The 0.35 deg worst-heading goal is missed in some draws; this says why: the noise alone,
// with the true constants and rotation, leaves the same worst heading (docs/calibration.md has
// its distribution: median 0.31 deg, above 0.35 deg in 23 % of draws). The fit may add little:
// a wrong rotation of 0.1 deg or a bias in the constants would show here as a larger excess.
TEST(VectorFit, TheWorstHeadingIsTheNoisesOwnNotTheFits) {
  const int draws = 50;
  double fit_mean = 0.0, truth_mean = 0.0;
  for (int d = 0; d < draws; ++d) {
    const auto samples = testing::simulate(mounted_spec(500 + d));
    const VectorReport v = calibrate_vector(samples, CalibrationOptions{});
    const double truth = truth_worst_heading_deg(samples);
    EXPECT_LT(v.metrics.heading_max_deg - truth, 0.1) << "draw " << d;
    fit_mean += v.metrics.heading_max_deg / draws;
    truth_mean += truth / draws;
  }
  EXPECT_NEAR(fit_mean / truth_mean, 1.0, 0.05);
}

TEST(VectorFit, StartsRightForAnyMountingNotOnlySmallOnes) {
  testing::SimulationSpec spec = mounted_spec(23);
  spec.mounting = rotation_exp(Vec3(0.0, 0.0, 1.0) * (170.0 / kDeg)) *
                  rotation_exp(Vec3(1.0, 0.0, 0.0) * (40.0 / kDeg));
  const VectorReport v = calibrate_vector(testing::simulate(spec), CalibrationOptions{});
  ASSERT_TRUE(v.fit.converged) << v.fit.stop_reason;
  EXPECT_LT(rotation_error_deg(v.rotation, spec.mounting).norm(), 0.05);
}

// Over independent noise draws the spread of the rotation error about each fixture axis must
// match the reported sigma within the 20 % goal. 200 draws put the sample std within ~5 %
// (1 / sqrt(2 * 200)) of the truth, so a miss means the sigma is wrong, not unlucky. Each fit
// takes about a millisecond: the 200 draws are the test itself (about 0.2 s).
TEST(VectorFit, RotationSigmaMatchesTheSpreadOverNoiseDraws) {
  const int draws = 200;
  Vec3 sum = Vec3::Zero(), sq = Vec3::Zero(), sigma = Vec3::Zero();
  for (int d = 0; d < draws; ++d) {
    const VectorReport v = calibrate_vector(testing::simulate(mounted_spec(500 + d)), {});
    ASSERT_TRUE(v.fit.converged);
    const Vec3 e = rotation_error_deg(v.rotation, oblique_mounting());
    sum += e;
    sq += e.cwiseProduct(e);
    sigma += v.rotation_sigma_deg;
  }
  for (int a = 0; a < 3; ++a) {
    const double mean = sum(a) / draws;
    const double spread = std::sqrt((sq(a) - draws * mean * mean) / (draws - 1));
    const double reported = sigma(a) / draws;
    EXPECT_GT(spread / reported, 0.8) << "axis " << a;
    EXPECT_LT(spread / reported, 1.2) << "axis " << a;
    EXPECT_LT(std::abs(mean), 4.0 * spread / std::sqrt(draws)) << "axis " << a;
  }
}

TEST(VectorFit, WithoutTheAppliedFieldSaysWhichColumnsItNeeds) {
  testing::SimulationSpec spec;
  spec.with_applied = false;
  try {
    calibrate_vector(testing::simulate(spec), CalibrationOptions{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bx,by,bz"), std::string::npos) << e.what();
  }
}

// A campaign: three fixture orientations, the residual field e of the Earth-field estimate in
// the coil frame, the sensor mounted 1.7 deg off. The fixture frame saw target + O e.
TEST(VectorFit, CampaignFitsTheResidualFieldAndTheRotationTogether) {
  const Vec3 e_ut(0.9, -0.6, 0.5);
  const Constants truth = Constants::paper_table1();
  const Eigen::Matrix3d mounting = oblique_mounting();
  std::mt19937_64 rng(31);
  std::normal_distribution<double> noise(0.0, 0.15);
  std::vector<OrientedSample> rows;
  long point = 0;
  for (const Eigen::Matrix3d& o :
       {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), Eigen::Matrix3d(Vec3(-1, -1, 1).asDiagonal()),
        Eigen::Matrix3d(Vec3(-1, 1, -1).asDiagonal())})
    for (const Vec3& d : equal_area_points(200)) {
      const Vec3 target_ut = 60.0 * d;
      const Vec3 sensor_ut = mounting.transpose() * (target_ut + o * e_ut);
      const Vec3 clean_ut = 60.0 * distort(truth, sensor_ut / 60.0);
      for (int k = 0; k < 4; ++k)
        rows.push_back({clean_ut + Vec3(noise(rng), noise(rng), noise(rng)), target_ut, o, point});
      ++point;
    }
  CalibrationOptions options;
  options.noise_ut = 0.15;
  const VectorReport v = calibrate_vector_campaign(rows, options);
  ASSERT_TRUE(v.fit.converged) << v.fit.stop_reason;
  ASSERT_TRUE(v.residual_field_ut && v.residual_field_sigma_ut);
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::abs((*v.residual_field_ut)(a) - e_ut(a)), 3.0 * (*v.residual_field_sigma_ut)(a))
        << "axis " << a << ": " << (*v.residual_field_ut)(a);
  EXPECT_LT(rotation_error_deg(v.rotation, mounting).norm(), 0.05);
  EXPECT_TRUE(v.verdict.accepted) << (v.verdict.reasons.empty() ? "" : v.verdict.reasons[0]);
}

TEST(VectorFit, CampaignInOneOrientationIsRefused) {
  std::vector<OrientedSample> rows;
  for (const Vec3& d : equal_area_points(50)) rows.push_back({60.0 * d, 60.0 * d, Eigen::Matrix3d::Identity(), -1});
  EXPECT_THROW(calibrate_vector_campaign(rows, CalibrationOptions{}), InputError);
}

}  // namespace
}  // namespace helmcal::calibration

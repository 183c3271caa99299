// The closed-form start: exact on the model's own data (C = 0), and the trivial solution it
// avoids is detected and refused when a fit does reach it.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "calibration/acceptance.hpp"
#include "calibration/closed_form_start.hpp"
#include "calibration/inverse_model.hpp"
#include "calibration/scalar_residual.hpp"
#include "calibration/solvers.hpp"
#include "hard_cases.hpp"

namespace helmcal::calibration {
namespace {

std::vector<Vec3> noise_free(const Constants& truth, int n) {
  std::vector<Vec3> raw;
  for (const Vec3& d : equal_area_points(n)) raw.push_back(distort(truth, d));
  return raw;
}

TEST(ClosedFormStart, TheConversionIsExactOnTheModelsOwnEllipsoid) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    // Scales within Li & Griffiths' constraint (axes within a factor 2), offsets up to 3 fields.
    Constants truth = testing::random_sensor(seed, 0.6 * static_cast<double>(seed), 0.75, 1.4, 10.0, 0.0);
    const StartEstimate start = closed_form_start(noise_free(truth, 300));
    EXPECT_EQ(start.method, "ellipsoid") << "seed " << seed;
    const ParameterVector error = start.constants.to_vector() - truth.to_vector();
    EXPECT_LT(error.cwiseAbs().maxCoeff(), 1e-8) << "seed " << seed << ": " << error.transpose();
    EXPECT_LT((start.centre - distort(truth, Vec3::Zero())).norm(), 1e-8);
  }
}

TEST(ClosedFormStart, TheReversedCholeskyFactorIsTheModelsMatrix) {
  Constants truth;
  truth.B = Vec3(1.3, 0.7, 1.1);
  truth.O_yx = 0.1;
  truth.O_zy = -0.15;
  truth.O_zx = 0.05;
  truth.A = Vec3(0.4, -2.0, 1.0);
  Eigen::Matrix3d l;
  l << 1.3, 0, 0, 0.1, 0.7, 0, 0.05, -0.15, 1.1;
  const Vec3 centre = -l.inverse() * truth.A;
  Constants k;
  ASSERT_TRUE(constants_from_ellipsoid(centre, l.transpose() * l, k));
  EXPECT_LT((k.to_vector() - truth.to_vector()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_FALSE(constants_from_ellipsoid(centre, -Eigen::Matrix3d::Identity(), k));
}

TEST(ClosedFormStart, ASphereWhenTheEllipsoidIsNotDetermined) {
  // Thirteen points on a sphere of radius 2 about (1, 0, 0): too few for a noisy ellipsoid to
  // beat the sphere's objective, exactly a sphere.
  std::vector<Vec3> raw;
  for (const Vec3& d : equal_area_points(13)) raw.push_back(Vec3(1, 0, 0) + 2.0 * d);
  Vec3 c;
  double r = 0;
  ASSERT_TRUE(fit_sphere(raw, c, r));
  EXPECT_NEAR(r, 2.0, 1e-12);
  EXPECT_LT((c - Vec3(1, 0, 0)).norm(), 1e-12);
  const StartEstimate start = closed_form_start(raw);
  EXPECT_NEAR(start.constants.B.x(), 0.5, 1e-8);
  EXPECT_LT((start.centre - Vec3(1, 0, 0)).norm(), 1e-8);
}

// The failure this start exists for: from the identity, LM on a sensor with an offset of 1.5
// fields falls into B -> 0. The detector refuses that fit; from the closed-form start the fit is
// the truth.
TEST(ClosedFormStart, TheIdentityStartCollapsesTheClosedFormDoesNotAndTheCollapseIsRefused) {
  const Constants truth = testing::random_sensor(3, 1.5);
  const auto samples = testing::readings(truth, uniform_random_points(400, 3), 60.0, 0.15, 3);
  std::vector<Vec3> raw;
  for (const Sample& s : samples) raw.push_back(s.reading_ut / 60.0);
  const ScalarResidual residual{&raw};
  const auto from_identity = levenberg_marquardt<kParameterCount>(
      residual, raw.size(), Constants::identity().to_vector(), nullptr, LmSettings{});
  FitResult collapsed;
  collapsed.constants = Constants::from_vector(from_identity.params);
  collapsed.converged = true;
  collapsed.start = closed_form_start(raw).constants;
  collapsed.start_method = "ellipsoid";
  ASSERT_LT(collapsed.constants.B.minCoeff(), 0.1) << "the identity start no longer collapses "
                                                      "here: pick a harder case";
  std::vector<Vec3> corrected;
  for (const Vec3& x : raw) corrected.push_back(correct(collapsed.constants, x));
  EXPECT_NE(collapse_problem(collapsed, corrected).find("trivial solution"), std::string::npos);
  const Verdict v = judge(collapsed, corrected, 1.0);
  ASSERT_FALSE(v.accepted);
  EXPECT_NE(v.reasons.front().find("trivial solution"), std::string::npos) << v.reasons.front();

  const FitResult fit = solve_lm(raw, CalibrationOptions{});
  EXPECT_TRUE(fit.converged);
  const ParameterVector z = (fit.constants.to_vector() - truth.to_vector()).cwiseQuotient(fit.sigma.to_vector());
  EXPECT_LT(z.cwiseAbs().maxCoeff(), 4.0) << z.transpose();
}

TEST(ClosedFormStart, TheDetectorLetsAGoodFitThrough) {
  FitResult fit;
  fit.constants = Constants::paper_table1();
  fit.start = fit.constants;
  fit.start_method = "ellipsoid";
  std::vector<Vec3> corrected = equal_area_points(200);
  EXPECT_TRUE(collapse_problem(fit, corrected).empty());
  fit.constants.B = Vec3::Constant(0.01);  // shrunk to 1 % of the start
  EXPECT_FALSE(collapse_problem(fit, corrected).empty());
}

}  // namespace
}  // namespace helmcal::calibration

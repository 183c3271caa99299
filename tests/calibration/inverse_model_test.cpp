#include <gtest/gtest.h>

#include "calibration/inverse_model.hpp"
#include "calibration/model_gradient.hpp"
#include "calibration/sphere_points.hpp"

namespace helmcal::calibration {
namespace {

TEST(InverseModel, CorrectAppliesEquation21) {
  const Constants k = Constants::paper_table1();
  const Vec3 raw(0.3, -0.5, 0.7);
  const Vec3 v = correct(k, raw);
  EXPECT_DOUBLE_EQ(v.x(), 0.0020 * 0.027 + 1.0193 * 0.3 - 0.4535);
  EXPECT_DOUBLE_EQ(v.y(), 0.0015 * -0.125 + 1.1066 * -0.5 - 0.0300 + 0.0992 * 0.3);
  EXPECT_DOUBLE_EQ(v.z(), 0.0079 * 0.343 + 1.1037 * 0.7 + 0.0641 - 0.0118 * -0.5 - 0.0165 * 0.3);
}

TEST(InverseModel, IdentityLeavesReadingsAlone) {
  const Vec3 raw(0.1, 0.2, -0.9);
  EXPECT_TRUE(correct(Constants::identity(), raw).isApprox(raw));
  EXPECT_TRUE(distort(Constants::identity(), raw).isApprox(raw));
}

TEST(InverseModel, DistortInvertsCorrect) {
  Constants k = Constants::paper_table1();
  k.C = Vec3(0.05, 0.02, 0.1);  // stronger cubics than Table I exercise the Newton solve
  for (const Vec3& d : equal_area_points(50)) {
    const Vec3 field = 1.7 * d;
    EXPECT_LT((correct(k, distort(k, field)) - field).norm(), 1e-12);
    EXPECT_LT((distort(k, correct(k, d)) - d).norm(), 1e-12);
  }
}

TEST(InverseModel, AnalyticGradientMatchesFiniteDifferences) {
  const Constants k = Constants::paper_table1();
  const Vec3 raw(0.4, 0.8, -0.3);
  const MagnitudeGradient g = magnitude_gradient(k, raw);
  EXPECT_NEAR(g.magnitude, correct(k, raw).norm(), 1e-15);
  const ParameterVector p = k.to_vector();
  for (int i = 0; i < kParameterCount; ++i) {
    ParameterVector hi = p, lo = p;
    hi(i) += 1e-6;
    lo(i) -= 1e-6;
    const double fd = (correct(Constants::from_vector(hi), raw).norm() -
                       correct(Constants::from_vector(lo), raw).norm()) / 2e-6;
    EXPECT_NEAR(g.d_params(i), fd, 1e-8) << parameter_name(i);
  }
}

}  // namespace
}  // namespace helmcal::calibration

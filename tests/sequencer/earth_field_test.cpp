#include <gtest/gtest.h>

#include <Eigen/LU>

#include "calibration/earth_field.hpp"

namespace helmcal::calibration {
namespace {

Mat3 true_k() { return (Mat3() << 40.0, 0.4, -0.2, 0.3, 41.0, 0.5, -0.1, 0.2, 39.0).finished(); }

std::array<ReversalReading, 3> reversal(const Mat3& k, const Vec3& e, const Vec3& offset, double i) {
  std::array<ReversalReading, 3> axes;
  for (int j = 0; j < 3; ++j) {
    axes[j].current_a = i;
    axes[j].plus_ut = e + k.col(j) * i + offset;
    axes[j].minus_ut = e - k.col(j) * i + offset;
  }
  return axes;
}

TEST(EarthField, ReversalRecoversMatrixAndFieldPlusReferenceOffset) {
  const Vec3 e(20.0, 1.5, 43.5), o(0.3, -0.2, 0.1);
  const EarthFieldEstimate est = estimate_earth_field(reversal(true_k(), e, o, 0.5));
  EXPECT_LT((est.coil_matrix_ut_per_a - true_k()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((est.earth_field_ut - (e + o)).norm(), 1e-12);
  EXPECT_LT(est.earth_field_sigma_ut.maxCoeff(), 1e-12);  // noiseless and consistent
}

TEST(EarthField, SigmaReflectsSampleNoiseAndSpread) {
  auto axes = reversal(true_k(), Vec3(20, 1.5, 43.5), Vec3::Zero(), 0.5);
  for (auto& a : axes) a.plus_sem_ut = a.minus_sem_ut = Vec3::Constant(0.03);
  const EarthFieldEstimate quiet = estimate_earth_field(axes);
  EXPECT_NEAR(quiet.earth_field_sigma_ut(0), std::sqrt(3 * 2 * 0.03 * 0.03 / 4) / 3, 1e-12);
  axes[0].plus_ut += Vec3(2.0, 0, 0);  // drift during the x reversal
  axes[0].minus_ut += Vec3(2.0, 0, 0);
  EXPECT_GT(estimate_earth_field(axes).earth_field_sigma_ut(0), 0.5);
}

TEST(EarthField, MatrixSigmaIsTheReversalsStandardErrorsInQuadratureOverTwiceTheCurrent) {
  auto axes = reversal(true_k(), Vec3(20, 1.5, 43.5), Vec3::Zero(), 0.5);
  for (auto& a : axes) a.plus_sem_ut = a.minus_sem_ut = Vec3::Constant(0.03);
  axes[2].minus_sem_ut = Vec3(0.04, 0.03, 0.03);
  const EarthFieldEstimate est = estimate_earth_field(axes);
  EXPECT_NEAR(est.coil_matrix_sigma_ut_per_a(1, 1), std::sqrt(2 * 0.03 * 0.03) / (2 * 0.5), 1e-12);
  EXPECT_NEAR(est.coil_matrix_sigma_ut_per_a(0, 2), std::sqrt(0.03 * 0.03 + 0.04 * 0.04) / (2 * 0.5), 1e-12);
}

TEST(EarthField, RejectsNonPositiveCurrent) {
  auto axes = reversal(true_k(), Vec3::Zero(), Vec3::Zero(), 0.5);
  axes[1].current_a = 0.0;
  EXPECT_THROW(estimate_earth_field(axes), std::invalid_argument);
}

TEST(EarthField, ChecksPassForAGoodEstimateAndNameTheBadOne) {
  EarthFieldEstimate est{Vec3(20, 1.5, 43.5), Vec3::Zero(), true_k()};
  EarthFieldBounds bounds;
  for (const Check& c : check_earth_field(est, Mat3::Identity() * 40.0, bounds)) EXPECT_TRUE(c.passed) << c.name << c.detail;

  EarthFieldEstimate reversed = est;
  reversed.coil_matrix_ut_per_a(1, 1) = -41.0;  // y coil wired backwards
  bool polarity_failed = false;
  for (const Check& c : check_earth_field(reversed, Mat3::Identity() * 40.0, bounds)) {
    if (c.name == "coil_polarity") polarity_failed = !c.passed;
  }
  EXPECT_TRUE(polarity_failed);

  EarthFieldEstimate strong = est;
  strong.earth_field_ut = Vec3(0, 0, 80);
  bool magnitude_failed = false;
  for (const Check& c : check_earth_field(strong, Mat3::Identity() * 40.0, bounds)) {
    if (c.name == "earth_field_magnitude") magnitude_failed = !c.passed;
  }
  EXPECT_TRUE(magnitude_failed);

  bool matrix_failed = false;
  for (const Check& c : check_earth_field(est, Mat3::Identity() * 30.0, bounds)) {
    if (c.name == "matches_configured_matrix") matrix_failed = !c.passed;
  }
  EXPECT_TRUE(matrix_failed);
}

TEST(EarthField, CompensationCurrentsPutTheTargetAtTheCentre) {
  const Vec3 e(20, 1.5, 43.5), b(10, -50, 30);
  const Vec3 i = compensation_currents_a(true_k(), e, b);
  EXPECT_LT((e + true_k() * i - b).norm(), 1e-10);
}

TEST(EarthField, WorstCaseCoversEveryAmbientFieldInTheBall) {
  const Vec3 b(0, 0, 60);
  const Vec3 bound = worst_case_currents_a(true_k(), b, 65.0);
  // Any E with |E| <= 65 must stay within the bound; the aligned worst case reaches it.
  const Mat3 inv = true_k().inverse();
  for (int j = 0; j < 3; ++j) {
    const Vec3 worst_e = -65.0 * inv.row(j).transpose().normalized() * (inv.row(j).dot(b) >= 0 ? 1 : -1);
    const Vec3 i = compensation_currents_a(true_k(), worst_e, b);
    EXPECT_NEAR(std::abs(i(j)), bound(j), 1e-9);
  }
}

}  // namespace
}  // namespace helmcal::calibration

#include <gtest/gtest.h>

#include "calibration/combine.hpp"
#include "hardware/orientation.hpp"

namespace helmcal::calibration {
namespace {

using hardware::Orientation;

OrientationSweep sweep(Orientation o, const Vec3& e, int points) {
  OrientationSweep s{std::string(hardware::to_string(o)), hardware::rotation(o), {}};
  for (long p = 0; p < points; ++p) {
    const Vec3 b(10.0 * p, -3.0, 5.0 + p);
    // The sensor sees b + R e (docs/calibration.md, "Joint fit over orientations"), two samples a point.
    s.points.push_back({p, b, {b + s.rotation * e, b + s.rotation * e + Vec3(0.2, 0, 0)}});
  }
  return s;
}

TEST(Combine, ThreeOrientationsLeaveAThirdOfTheResidualFourCancelIt) {
  const Vec3 e(0.3, -0.6, 0.9);
  std::vector<OrientationSweep> three{sweep(Orientation::initial, e, 3), sweep(Orientation::z180, e, 3),
                                      sweep(Orientation::y180, e, 3)};
  const Mat3 f3 = residual_factor(three);
  EXPECT_LT((f3 - Mat3(Vec3(-1, 1, 1).asDiagonal()) / 3.0).norm(), 1e-12);
  const auto avg3 = average_orientations(three);
  ASSERT_EQ(avg3.size(), 6u);
  for (std::size_t k = 0; k < avg3.size(); ++k) {
    const Vec3 sample_shift = k % 2 ? Vec3(0.2, 0, 0) : Vec3::Zero();  // sample index is kept
    EXPECT_LT((avg3[k].reading_ut - avg3[k].target_ut - f3 * e - sample_shift).norm(), 1e-12);
  }
  auto four = three;
  four.push_back(sweep(Orientation::x180, e, 3));
  EXPECT_LT(residual_factor(four).norm(), 1e-12);
  const auto combined = average_orientations(four);
  ASSERT_EQ(combined.size(), 6u);  // 3 points x 2 samples
  EXPECT_LT((combined[0].reading_ut - combined[0].target_ut).norm(), 1e-12);
  EXPECT_LT((combined[1].reading_ut - combined[1].target_ut - Vec3(0.2, 0, 0)).norm(), 1e-12);
}

TEST(Combine, LeavesOutPointsMissingFromASweep) {
  auto a = sweep(Orientation::initial, Vec3::Zero(), 4);
  auto b = sweep(Orientation::z180, Vec3::Zero(), 4);
  b.points.erase(b.points.begin() + 2);  // point 2 never measured in z180
  const auto combined = average_orientations({a, b});
  for (const auto& c : combined) EXPECT_NE(c.point, 2);
  EXPECT_EQ(combined.size(), 6u);
  EXPECT_EQ(points_missing_somewhere({a, b}), std::vector<long>{2});
}

// The fit takes each combined sample's target as its applied field, with its point and reading.
TEST(Combine, CombinedSamplesBecomeSamplesWithTheTargetApplied) {
  const std::vector<CombinedSample> rows{{4, Vec3(1, 2, 3), Vec3(0, 0, 60)}, {7, Vec3(-1, 0, 5), Vec3(60, 0, 0)}};
  const std::vector<Sample> samples = to_samples(rows);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[1].point, 7);
  EXPECT_EQ(samples[1].reading_ut, Vec3(-1, 0, 5));
  ASSERT_TRUE(samples[1].applied_ut);
  EXPECT_EQ(*samples[1].applied_ut, Vec3(60, 0, 0));
  EXPECT_FALSE(samples[0].overflow);
}

}  // namespace
}  // namespace helmcal::calibration

#include <gtest/gtest.h>

#include <cmath>

#include "calibration/sphere_points.hpp"

namespace helmcal::calibration {
namespace {

TEST(SpherePoints, EqualAreaSlicesOnePointEach) {
  const int n = 200;
  const auto points = equal_area_points(n);
  ASSERT_EQ(points.size(), 200u);
  Vec3 mean = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(points[i].norm(), 1.0, 1e-12);
    EXPECT_NEAR(points[i].z(), 1.0 - (2.0 * i + 1.0) / n, 1e-12);  // centre of slice i
    mean += points[i];
  }
  EXPECT_LT((mean / n).norm(), 0.01);  // balanced: no side of the sphere favoured
}

TEST(SpherePoints, GoldenAngleKeepsNeighboursApart) {
  const auto points = equal_area_points(200);
  double closest = 10.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j)
      closest = std::min(closest, (points[i] - points[j]).norm());
  // 200 points on a unit sphere: area 4 pi / 200 each, spacing ~ 0.25. A clustered set
  // (same azimuth every slice) would have pairs 0.01 apart.
  EXPECT_GT(closest, 0.15);
}

TEST(SpherePoints, UniformRandomIsReproducibleAndUnit) {
  const auto a = uniform_random_points(500, 42), b = uniform_random_points(500, 42),
             c = uniform_random_points(500, 43);
  ASSERT_EQ(a.size(), 500u);
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].norm(), 1.0, 1e-12);
    EXPECT_EQ(a[i], b[i]);
    mean += a[i];
  }
  EXPECT_NE(a[0], c[0]);
  EXPECT_LT((mean / 500.0).norm(), 0.15);  // 3 sigma of the mean of 500 unit vectors is ~0.08
}

}  // namespace
}  // namespace helmcal::calibration

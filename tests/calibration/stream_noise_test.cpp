// The noise of a stream from its second differences; a sweep of separate points is not a stream.
#include <gtest/gtest.h>

#include <random>

#include "calibration/stream_noise.hpp"
#include "hard_cases.hpp"

namespace helmcal::calibration {
namespace {

TEST(StreamNoise, SecondDifferencesGiveThePerAxisNoiseOfASlowRotation) {
  std::mt19937_64 rng(5);
  const Vec3 sigma(0.1, 0.2, 0.4);
  std::vector<Vec3> x;
  for (const Vec3& d : testing::slow_rotation(20000)) {
    Vec3 n;
    for (int a = 0; a < 3; ++a) n(a) = std::normal_distribution<double>(0.0, sigma(a))(rng);
    x.push_back(50.0 * d + Vec3(30, -20, 10) + n);
  }
  // A few glitches do not move the robust scale.
  for (int i = 100; i < 20000; i += 1000) x[static_cast<std::size_t>(i)] += Vec3(40, 40, 40);
  const auto s = stream_noise_ut(x, 50.0);
  ASSERT_TRUE(s);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR((*s)(a), sigma(a), 0.05 * sigma(a)) << "axis " << a;
}

TEST(StreamNoise, ASweepOfSeparatePointsIsNotAStream) {
  std::vector<Vec3> x;
  for (const Vec3& d : equal_area_points(400)) x.push_back(60.0 * d);
  EXPECT_FALSE(stream_noise_ut(x, 60.0));
  EXPECT_FALSE(stream_noise_ut(std::vector<Vec3>(50, Vec3(1, 2, 3)), 60.0));  // too few rows
}

}  // namespace
}  // namespace helmcal::calibration

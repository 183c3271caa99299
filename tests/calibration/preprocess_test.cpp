#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "calibration/preprocess.hpp"

namespace helmcal::calibration {
namespace {

TEST(Preprocess, AveragesRepeatsNormalisesAndCountsRejections) {
  std::vector<Sample> rows;
  rows.push_back({Vec3(60, 0, 0), 5, Vec3(60, 0, 0), false});
  rows.push_back({Vec3(62, 2, 0), 5, Vec3(60, 0, 0), false});
  rows.push_back({Vec3(0, 30, 0), -1, std::nullopt, false});
  rows.push_back({Vec3(0, 0, 30), -1, std::nullopt, false});
  rows.push_back({Vec3(std::nan(""), 0, 0), 9, std::nullopt, false});
  rows.push_back({Vec3(1, 1, 1), 9, std::nullopt, true});
  rows.push_back({Vec3(std::numeric_limits<double>::infinity(), 0, 0), -1, std::nullopt, false});
  const PreparedData d = prepare(rows, 60.0, 1);
  EXPECT_EQ(d.rows_used, 4);
  EXPECT_EQ(d.rejected_non_finite, 2);
  EXPECT_EQ(d.rejected_overflow, 1);
  ASSERT_EQ(d.raw.size(), 3u);  // point 5 averaged, two points of their own
  bool found_average = false;
  for (std::size_t i = 0; i < d.raw.size(); ++i) {
    if (d.samples_per_point[i] == 2) {
      found_average = true;
      EXPECT_TRUE(d.raw[i].isApprox(Vec3(61.0 / 60.0, 1.0 / 60.0, 0.0)));
      ASSERT_TRUE(d.applied[i]);
      EXPECT_TRUE(d.applied[i]->isApprox(Vec3(1, 0, 0)));
    } else {
      EXPECT_FALSE(d.applied[i]);
    }
  }
  EXPECT_TRUE(found_average);
  // Scatter of point 5 about its mean: (1^2 + 1^2 + 0) * 2 = 4 over 3 dof.
  ASSERT_TRUE(d.repeat_noise_ut);
  EXPECT_NEAR(*d.repeat_noise_ut, std::sqrt(4.0 / 3.0), 1e-12);
  EXPECT_EQ(d.repeat_noise_dof, 3);
}

TEST(Preprocess, ShuffleIsSeededAndAPermutation) {
  std::vector<Sample> rows;
  for (int i = 0; i < 50; ++i) rows.push_back({Vec3(i, 0, 0), i, std::nullopt, false});
  const auto a = prepare(rows, 1.0, 3), b = prepare(rows, 1.0, 3), c = prepare(rows, 1.0, 4);
  std::vector<int> seen(50, 0);
  bool moved = false, differs = false;
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(a.raw[i], b.raw[i]);
    ++seen[static_cast<int>(a.raw[i].x())];
    moved = moved || a.raw[i].x() != i;
    differs = differs || a.raw[i] != c.raw[i];
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_TRUE(moved);
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace helmcal::calibration

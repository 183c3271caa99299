#include <gtest/gtest.h>

#include "calibration/calibrate.hpp"
#include "calibration/heading.hpp"
#include "simulated_data.hpp"

namespace helmcal::calibration {
namespace {

TEST(Heading, AzimuthFromXTowardsY) {
  EXPECT_DOUBLE_EQ(heading_deg(Vec3(1, 0, 0.5)), 0.0);
  EXPECT_DOUBLE_EQ(heading_deg(Vec3(1, 1, 0)), 45.0);
  EXPECT_DOUBLE_EQ(heading_deg(Vec3(0, -2, 0)), -90.0);
  EXPECT_DOUBLE_EQ(heading_difference_deg(179.0, -179.0), -2.0);
  EXPECT_DOUBLE_EQ(heading_difference_deg(-179.0, 179.0), 2.0);
  EXPECT_DOUBLE_EQ(heading_difference_deg(10.0, -170.0), 180.0);
}

TEST(Heading, ErrorSkipsPointsNearThePoles) {
  const std::vector<Vec3> applied{Vec3(1, 0, 0), Vec3(0.1, 0, 1)};
  const std::vector<Vec3> measured{Vec3(1, 0.1, 0), Vec3(0, 0.1, 1)};  // 2nd: 90 deg, but polar
  const auto h = heading_error(measured, applied);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->max_deg, 5.710593, 1e-5);  // atan(0.1)
  EXPECT_NEAR(h->rms_deg, 5.710593, 1e-5);
  EXPECT_FALSE(heading_error({Vec3(0, 0, 1)}, {Vec3(0, 0, 1)}));
}

TEST(Heading, CalibrationShrinksHeadingErrorAsThePaperReports) {
  const CalibrationReport r = calibrate(testing::simulate({}), CalibrationOptions{});
  ASSERT_TRUE(r.heading_before && r.heading_offsets_only && r.heading_after);
  // Raw: tens of degrees, mostly from the offsets; offsets only: a few degrees; all: noise.
  EXPECT_GT(r.heading_before->max_deg, 30.0);
  EXPECT_LT(r.heading_offsets_only->max_deg, 10.0);
  EXPECT_GT(r.heading_offsets_only->max_deg, 2.0);
  EXPECT_LT(r.heading_after->max_deg, 0.5);
  EXPECT_FALSE(calibrate(testing::simulate({.with_applied = false}), CalibrationOptions{}).heading_after);
}

}  // namespace
}  // namespace helmcal::calibration

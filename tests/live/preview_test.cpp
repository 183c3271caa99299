// The preview calibration of a campaign of two sensors fits the primary's rows only: a second
// magnetometer's rows averaged into the same points would spread each point's samples by the
// sensors' difference (tens of uT here), which the noise floor and residuals show.
#include "live/preview.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "support/temp_dir.hpp"
#include "tests/live/two_sensors.hpp"

namespace helmcal::live {
namespace {

using test_support::TempDir;

std::string csv_of(const std::vector<test::SensorTruth>& sensors) {
  std::string text = runfolder::measurements_header({{"procedure", "two-sensors"}});
  for (long p = 0; p < 24; ++p) text += runfolder::to_csv(test::point_rows("initial", p, sensors));
  return text;
}

TEST(Preview, ACampaignOfTwoSensorsFitsThePrimarysRowsAsIfItWereAlone) {
  TempDir dir("preview-two");
  std::ofstream(dir.path() / "alone.csv") << csv_of({test::kAdcs});
  std::ofstream(dir.path() / "two.csv") << csv_of({test::kAdcs, test::kBoom});
  const auto alone = preview_of((dir.path() / "alone.csv").string(), "initial")["preview"];
  const auto two = preview_of((dir.path() / "two.csv").string(), "initial")["preview"];
  ASSERT_TRUE(alone.contains("residual_std_ut")) << alone.dump();
  ASSERT_TRUE(two.contains("residual_std_ut")) << two.dump();
  EXPECT_EQ(two["sensor"], "adcs");
  EXPECT_EQ(two["points"], 24);
  // The samples are 0.5 uT either side of the reading: that is the primary's own scatter.
  EXPECT_LT(two["noise_floor_ut"].get<double>(), 1.0) << two.dump();
  EXPECT_DOUBLE_EQ(two["noise_floor_ut"].get<double>(), alone["noise_floor_ut"].get<double>());
  EXPECT_DOUBLE_EQ(two["residual_std_ut"].get<double>(), alone["residual_std_ut"].get<double>());
  EXPECT_EQ(two["residuals"], alone["residuals"]);
}

}  // namespace
}  // namespace helmcal::live

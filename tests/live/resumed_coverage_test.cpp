#include "live/resumed_coverage.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "live/live_state.hpp"
#include "support/temp_dir.hpp"
#include "tests/live/two_sensors.hpp"

namespace helmcal::live {
namespace {

using test_support::TempDir;

// measurements.csv as the sequencer writes it (src/sequencer/measurements.cpp's header), with a
// point of two samples, an invalid sample, and a torn last line as a crash leaves it.
constexpr const char* kCsv =
    "# helmcal measurements\n"
    "# procedure: quick-check\n"
    "orientation,point,sample,target_coil_x_ut,target_coil_y_ut,target_coil_z_ut,target_sensor_x_ut,"
    "target_sensor_y_ut,target_sensor_z_ut,set_x_a,set_y_a,set_z_a,readback_x_a,readback_y_a,readback_z_a,raw_0,"
    "raw_1,raw_2,x_ut,y_ut,z_ut,overflow,invalid,time\n"
    "initial,0,0,17,0,57.5,17,0,57.5,0,0,0,0,0,0,1,2,3,40,-2,48,0,0,T\n"
    "initial,0,1,17,0,57.5,17,0,57.5,0,0,0,0,0,0,1,2,3,42,-4,50,0,0,T\n"
    "initial,3,0,25,33,42,25,33,42,0,0,0,0,0,0,1,2,3,51,27,35,0,0,T\n"
    "initial,3,1,25,33,42,25,33,42,0,0,0,0,0,0,1,2,3,999,999,999,0,1,T\n"
    "z180,0,0,-17,0,57.5,17,0,-57.5,0,0,0,0,0,0,1,2,3,10,20,30,0,0,T\n"
    "z180,1,0,-17,0,57.5,17,0,-57.5,0,0,0,0,0,0,1,2\n";

TEST(ResumedCoverage, OneEntryPerRecordedPointWithTheMeanOfItsValidSamples) {
  TempDir dir("resumed-coverage");
  std::ofstream(dir.path() / "measurements.csv") << kCsv;
  const auto c = coverage_from_measurements((dir.path() / "measurements.csv").string());
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0]["sweep"], "initial");
  EXPECT_EQ(c[0]["sensor"], "sensor") << "a file from before the sensor column is its one sensor's";
  EXPECT_EQ(c[0]["target_ut"], nlohmann::json({17.0, 0.0, 57.5}));
  EXPECT_EQ(c[0]["measured_ut"], nlohmann::json({41.0, -3.0, 49.0}));
  EXPECT_EQ(c[1]["measured_ut"], nlohmann::json({51.0, 27.0, 35.0})) << "the invalid sample was averaged in";
  EXPECT_EQ(c[2]["sweep"], "z180");
  EXPECT_EQ(c[2]["target_ut"], nlohmann::json({17.0, 0.0, -57.5})) << "the sensor-frame target, not the coil's";
}

TEST(ResumedCoverage, TheEventSeedsTheSnapshotsCoverageAndLaterPointsAppend) {
  TempDir dir("resumed-coverage-event");
  std::ofstream(dir.path() / "measurements.csv") << kCsv;
  LiveState state;
  state.apply(resumed_coverage_event(dir.path().string()));
  state.apply({{"type", "point"}, {"last_point", {{"sweep", "z180"}, {"point", 1}, {"target_ut", {1, 2, 3}},
                                                   {"measured_ut", {4, 5, 6}}}}});
  ASSERT_EQ(state.snapshot()["coverage"].size(), 4u);
  EXPECT_EQ(state.snapshot()["coverage"][3]["target_ut"], nlohmann::json({1, 2, 3}));
}

// A campaign of two sensors, the second left out after the first sweep: the file's rows give each
// sensor its own entries (one per point), each the mean of that sensor's valid samples only.
TEST(ResumedCoverage, TwoSensorsRowsGiveEachSensorItsOwnEntriesAndMeans) {
  TempDir dir("resumed-coverage-two");
  std::string text = runfolder::measurements_header({{"procedure", "two-sensors"}});
  for (long p = 0; p < 6; ++p) text += runfolder::to_csv(test::point_rows("initial", p, {test::kAdcs, test::kBoom}));
  for (long p = 0; p < 4; ++p) text += runfolder::to_csv(test::point_rows("z180", p, {test::kAdcs}));
  std::ofstream(dir.path() / "measurements.csv") << text;
  const auto c = coverage_from_measurements((dir.path() / "measurements.csv").string());
  std::map<std::string, long> entries;
  std::map<std::string, std::map<std::string, long>> per_sweep;
  for (const auto& e : c) {
    const std::string sensor = e["sensor"], sweep = e["sweep"];
    const long point = per_sweep[sensor][sweep]++;
    ++entries[sensor];
    const Eigen::Vector3d target = test::target_of(sweep, point);
    const Eigen::Vector3d expected = (sensor == "adcs" ? test::kAdcs : test::kBoom).reading_ut(target);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(e["target_ut"][k].get<double>(), target(k), 1e-12) << sensor << " " << sweep << " " << point;
      EXPECT_NEAR(e["measured_ut"][k].get<double>(), expected(k), 1e-9) << sensor << " " << sweep << " " << point;
    }
  }
  EXPECT_EQ(entries, (std::map<std::string, long>{{"adcs", 10}, {"boom", 6}}));
  EXPECT_EQ(per_sweep["boom"]["z180"], 0);
  EXPECT_EQ(c.size(), 16u);
  // The live model takes the list whole and appends each later point once per sensor.
  LiveState state;
  state.apply(resumed_coverage_event(dir.path().string()));
  state.apply({{"type", "point"},
               {"last_point", {{"sweep", "z180"}, {"point", 4}, {"sensor", "adcs"}, {"target_ut", {1, 2, 3}}}},
               {"sensors", {{{"sensor", "adcs"}, {"field_ut", {4, 5, 6}}}, {{"sensor", "boom"}, {"field_ut", {7, 8, 9}}}}}});
  ASSERT_EQ(state.snapshot()["coverage"].size(), 18u);
  EXPECT_EQ(state.snapshot()["coverage"][17]["sensor"], "boom");
  EXPECT_EQ(state.snapshot()["coverage"][17]["measured_ut"], nlohmann::json({7, 8, 9}));
}

TEST(ResumedCoverage, NoFileIsAnEmptyMap) {
  TempDir dir("resumed-coverage-none");
  EXPECT_TRUE(coverage_from_measurements((dir.path() / "measurements.csv").string()).empty());
}

}  // namespace
}  // namespace helmcal::live

// playback.csv and playback_samples.csv: the columns users' scripts and the report read, a row
// written and read back, the cut last line a crash leaves, a torn row.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "runfolder/playback_rows_file.hpp"
#include "support/temp_dir.hpp"

namespace helmcal::runfolder {
namespace {

namespace fs = std::filesystem;
using Vec3 = Eigen::Vector3d;

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

PlaybackRow some_row(long update) {
  PlaybackRow r;
  r.update = update;
  r.t_scheduled_s = 0.05 * static_cast<double>(update);
  r.t_actual_s = r.t_scheduled_s + 0.000125;
  r.target_ut = Vec3(30.5, -12.25, 40.0);
  r.set_a = Vec3(0.125, -0.5, 0.75);
  r.readback_a = Vec3(0.125, -0.5, 0.75);
  r.reference_t_s = 1.5;
  r.reference_ut = Vec3(30.5, -12.25, 40.03125);
  r.sensor_t_s = 1.5;
  r.sensor_ut = Vec3(33.5, -11.0, 40.0);
  r.loop = 1;
  r.profile_line = 7;
  r.checks = {{Vec3(30.5, -12.0, 40.0), Vec3(0.0, 0.25, 0.0)}};
  return r;
}

TEST(PlaybackRowsFile, GoldenColumns) {
  EXPECT_EQ(std::string(PlaybackRowsFile::kFileName), "playback.csv");
  EXPECT_EQ(std::string(PlaybackSamplesFile::kFileName), "playback_samples.csv");
  EXPECT_EQ(playback_rows_header({}),
            "update,t_scheduled_s,t_actual_s,target_x_ut,target_y_ut,target_z_ut,set_x_a,set_y_a,set_z_a,readback_x_a,"
            "readback_y_a,readback_z_a,reference_t_s,reference_x_ut,reference_y_ut,reference_z_ut,sensor_t_s,"
            "sensor_x_ut,sensor_y_ut,sensor_z_ut,loop,profile_line\n");
  const std::string with_check = playback_rows_header({"scalar", "vector"});
  EXPECT_NE(with_check.find(",profile_line,scalar_x_ut,scalar_y_ut,scalar_z_ut,scalar_error_x_ut,scalar_error_y_ut,"
                            "scalar_error_z_ut,vector_x_ut,vector_y_ut,vector_z_ut,vector_error_x_ut,"
                            "vector_error_y_ut,vector_error_z_ut\n"),
            std::string::npos)
      << with_check;
  EXPECT_EQ(playback_samples_header(), "update,t_s,x_ut,y_ut,z_ut,overflow,invalid\n");
}

// The fixed decimals the files have always had: times and currents 6, fields 5, a flagged check nan.
TEST(PlaybackRowsFile, RowsKeepTheirFixedDecimals) {
  PlaybackRow r = some_row(1);
  r.checks[0].error_ut(2) = std::nan("");
  EXPECT_EQ(to_csv(r),
            "1,0.050000,0.050125,30.50000,-12.25000,40.00000,0.125000,-0.500000,0.750000,0.125000,-0.500000,0.750000,"
            "1.500000,30.50000,-12.25000,40.03125,1.500000,33.50000,-11.00000,40.00000,1,7,30.50000,-12.00000,"
            "40.00000,0.00000,0.25000,nan\n");
  EXPECT_EQ(to_csv(PlaybackSampleRow{3, 0.25, Vec3(1.5, -2, 3.125), true, false}),
            "3,0.250000,1.50000,-2.00000,3.12500,1,0\n");
}

TEST(PlaybackRowsFile, WrittenRowsReadBack) {
  test_support::TempDir dir("playback-rows");
  const fs::path p = dir.path() / PlaybackRowsFile::kFileName;
  std::string text = playback_rows_header({"scalar"});
  for (long u = 0; u < 3; ++u) text += to_csv(some_row(u));
  std::ofstream(p) << text;
  const PlaybackRows back = read_playback_rows(p.string());
  EXPECT_TRUE(back.bad_row.empty()) << back.bad_row;
  EXPECT_EQ(back.methods, std::vector<std::string>{"scalar"});
  ASSERT_EQ(back.rows.size(), 3u);
  const PlaybackRow want = some_row(2);
  const PlaybackRow& got = back.rows[2];
  EXPECT_EQ(got.update, 2);
  EXPECT_DOUBLE_EQ(got.t_scheduled_s, want.t_scheduled_s);
  EXPECT_DOUBLE_EQ(got.t_actual_s, want.t_actual_s);
  EXPECT_EQ(got.target_ut, want.target_ut);
  EXPECT_EQ(got.set_a, want.set_a);
  EXPECT_EQ(got.readback_a, want.readback_a);
  EXPECT_EQ(got.reference_ut, want.reference_ut);
  EXPECT_EQ(got.sensor_ut, want.sensor_ut);
  EXPECT_EQ(got.loop, 1);
  EXPECT_EQ(got.profile_line, 7);
  ASSERT_EQ(got.checks.size(), 1u);
  EXPECT_EQ(got.checks[0].corrected_ut, want.checks[0].corrected_ut);
  EXPECT_EQ(got.checks[0].error_ut, want.checks[0].error_ut);
}

// A row cut mid-line ends the rows before it, saying where; every complete row is still read.
TEST(PlaybackRowsFile, ATornRowEndsTheRowsAndSaysWhere) {
  test_support::TempDir dir("playback-torn");
  const fs::path p = dir.path() / PlaybackRowsFile::kFileName;
  std::ofstream(p) << playback_rows_header({"scalar"}) << to_csv(some_row(0)) << to_csv(some_row(1)) << "2,0.1";
  const PlaybackRows back = read_playback_rows(p.string());
  EXPECT_EQ(back.rows.size(), 2u);
  EXPECT_NE(back.bad_row.find(p.string() + ":4:"), std::string::npos) << back.bad_row;
  std::ofstream(p, std::ios::trunc) << "update,t_actual_s\n0,1\n";
  EXPECT_THROW(read_playback_rows(p.string()), InputError);
}

// What resume does before it plays on: a cut last line is cut from the file, whole rows counted.
TEST(PlaybackRowsFile, RepairCutsTheCutLastLineAndCountsTheRows) {
  test_support::TempDir dir("playback-repair");
  const fs::path p = dir.path() / PlaybackRowsFile::kFileName;
  EXPECT_EQ(repair_playback_rows(p.string()), 0);  // no file yet
  const std::string whole = playback_rows_header({"scalar"}) + to_csv(some_row(0)) + to_csv(some_row(1));
  std::ofstream(p, std::ios::binary) << whole << "2,0.1";
  EXPECT_EQ(repair_playback_rows(p.string()), 2);
  EXPECT_EQ(text_of(p), whole);
  EXPECT_EQ(repair_playback_rows(p.string()), 2);  // a whole file stays as it is
  EXPECT_EQ(text_of(p), whole);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << "update,t_sch";
  EXPECT_EQ(repair_playback_rows(p.string()), 0);
  EXPECT_EQ(text_of(p), "");
}

}  // namespace
}  // namespace helmcal::runfolder

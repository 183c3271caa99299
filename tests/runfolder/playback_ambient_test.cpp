// playback.csv with a monitor: the ambient columns come last, after any calibration check's,
// and read back; a file without them (every playback before the monitor) reads with none.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runfolder/playback_rows_file.hpp"
#include "support/temp_dir.hpp"

namespace helmcal::runfolder {
namespace playback_ambient_test {

namespace fs = std::filesystem;
using Vec3 = Eigen::Vector3d;

PlaybackRow row_with(long update, std::optional<Vec3> ambient) {
  PlaybackRow r;
  r.update = update;
  r.target_ut = Vec3(30.5, -12.25, 40.0);
  r.reference_ut = Vec3(30.5, -12.25, 40.03125);
  r.checks = {{Vec3(30.5, -12.0, 40.0), Vec3(0.0, 0.25, 0.0)}};
  r.ambient_ut = ambient;
  return r;
}

TEST(PlaybackAmbient, TheColumnsComeLastAndReadBack) {
  const std::string header = playback_rows_header({"scalar"}, true);
  EXPECT_NE(header.find(",scalar_error_z_ut,ambient_x_ut,ambient_y_ut,ambient_z_ut\n"), std::string::npos) << header;
  const std::string line = to_csv(row_with(4, Vec3(0.125, -0.5, 0.03125)));
  EXPECT_NE(line.find(",0.25000,0.00000,0.12500,-0.50000,0.03125\n"), std::string::npos) << line;
  test_support::TempDir dir("playback-ambient");
  const fs::path p = dir.path() / PlaybackRowsFile::kFileName;
  std::ofstream(p) << header << line << to_csv(row_with(5, Vec3(0.25, 0, 0)));
  const PlaybackRows back = read_playback_rows(p.string());
  EXPECT_TRUE(back.bad_row.empty()) << back.bad_row;
  ASSERT_EQ(back.rows.size(), 2u);
  ASSERT_TRUE(back.rows[0].ambient_ut.has_value());
  EXPECT_EQ(*back.rows[0].ambient_ut, Vec3(0.125, -0.5, 0.03125));
  EXPECT_EQ(back.rows[0].checks.size(), 1u);
  EXPECT_EQ(*back.rows[1].ambient_ut, Vec3(0.25, 0, 0));
}

TEST(PlaybackAmbient, AFileWithoutTheColumnsReadsWithNone) {
  test_support::TempDir dir("playback-no-ambient");
  const fs::path p = dir.path() / PlaybackRowsFile::kFileName;
  std::ofstream(p) << playback_rows_header({"scalar"}) << to_csv(row_with(0, std::nullopt));
  const PlaybackRows back = read_playback_rows(p.string());
  EXPECT_TRUE(back.bad_row.empty()) << back.bad_row;
  ASSERT_EQ(back.rows.size(), 1u);
  EXPECT_FALSE(back.rows[0].ambient_ut.has_value());
  EXPECT_EQ(playback_rows_header({}, false).find("ambient"), std::string::npos);
}

}  // namespace playback_ambient_test
}  // namespace helmcal::runfolder

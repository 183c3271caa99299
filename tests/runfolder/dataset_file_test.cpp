#include <gtest/gtest.h>

#include "tests/support/temp_dir.hpp"
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "runfolder/dataset_file.hpp"

namespace helmcal::runfolder {
namespace {

namespace fs = std::filesystem;
using calibration::Sample;
using calibration::Vec3;

class DatasetFileTest : public ::testing::Test {
 protected:
  test_support::TempDir scratch_{"dataset-csv"};
  const fs::path dir_ = scratch_.path();
  std::string write(const std::string& text) {
    const std::string p = (dir_ / "d.csv").string();
    std::ofstream(p) << text;
    return p;
  }
  std::string error_of(const std::string& text) {
    const std::string p = write(text);
    try {
      read_dataset(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
};

TEST_F(DatasetFileTest, ColumnsInAnyOrderCommentsAndExtrasTolerated) {
  const auto s = read_dataset(write(
      "# field 60 uT\n  # indented comment\nnote, Z ,overflow,y,x,point\n"
      "a,3.5,0,2,1,7\n\nb,-1e1,1,+0.5,-2,7\r\nc,nan,0,0,0,-1\n"));
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].reading_ut, Vec3(1, 2, 3.5));
  EXPECT_EQ(s[0].point, 7);
  EXPECT_FALSE(s[0].overflow);
  EXPECT_FALSE(s[0].applied_ut);
  EXPECT_EQ(s[1].reading_ut, Vec3(-2, 0.5, -10));
  EXPECT_TRUE(s[1].overflow);
  EXPECT_TRUE(std::isnan(s[2].reading_ut.z()));  // kept: the core counts and drops it
  EXPECT_EQ(s[2].point, -1);
}

TEST_F(DatasetFileTest, AppliedFieldRead) {
  const auto s = read_dataset(write("x,y,z,bx,by,bz\n1,2,3,4,5,6\n"));
  ASSERT_TRUE(s[0].applied_ut);
  EXPECT_EQ(*s[0].applied_ut, Vec3(4, 5, 6));
}

TEST_F(DatasetFileTest, BadInputNamesFileLineAndWhatToDo) {
  const std::string p = (dir_ / "d.csv").string();
  EXPECT_EQ(error_of("x,y\n1,2\n"),
            p + ":1: missing column 'z' in the header; the file needs columns x,y,z (sensor "
                "reading in uT)");
  EXPECT_NE(error_of("# c\nx,y,z\n1,2,3\n1,two,3\n").find(p + ":4: column 'y': 'two' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of("x,y,z\n1,2\n").find(p + ":2: expected 3 fields"), std::string::npos);
  EXPECT_NE(error_of("x,y,z,bx,by\n1,2,3,4,5\n").find("missing column 'bz'"), std::string::npos);
  EXPECT_NE(error_of("x,y,z,point\n1,2,3,1.5\n").find(":2: column 'point': '1.5'"),
            std::string::npos);
  EXPECT_NE(error_of("x,y,z,overflow\n1,2,3,maybe\n").find("must be 0 or 1"), std::string::npos);
  EXPECT_NE(error_of("").find(p + ": the file is empty"), std::string::npos);
  EXPECT_NE(error_of("x,y,z\n").find("no data rows"), std::string::npos);
  EXPECT_THROW(read_dataset((dir_ / "missing.csv").string()), InputError);
}

TEST_F(DatasetFileTest, WriteThenReadRoundTrips) {
  std::vector<Sample> in{{Vec3(1.25, -2.5, 60.125), 3, Vec3(0, 0, 60), false},
                         {Vec3(0.1, 0.2, 0.3), 4, Vec3(1, 2, 3), true}};
  const std::string p = (dir_ / "w.csv").string();
  write_dataset(p, in, {"helmcal test", "field_ut = 60"});
  std::ifstream f(p);
  std::string first;
  std::getline(f, first);
  EXPECT_EQ(first, "# helmcal test");
  const auto out = read_dataset(p);
  ASSERT_EQ(out.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(out[i].reading_ut, in[i].reading_ut);
    EXPECT_EQ(out[i].point, in[i].point);
    EXPECT_EQ(*out[i].applied_ut, *in[i].applied_ut);
    EXPECT_EQ(out[i].overflow, in[i].overflow);
  }
}

// The header the combine step writes and `helmcal calibrate` reads: point,x,y,z,bx,by,bz, the
// overflow column only when a sample overflowed, no applied columns when a sample lacks one.
TEST_F(DatasetFileTest, GoldenColumns) {
  const std::vector<Sample> run{{Vec3(1, 2, 3), 0, Vec3(4, 5, 6), false}};
  EXPECT_EQ(dataset_text(run), "point,x,y,z,bx,by,bz\n0,1,2,3,4,5,6\n");
  const std::vector<Sample> flagged{{Vec3(1, 2, 3), 0, Vec3(4, 5, 6), false}, {Vec3(7, 8, 9), 1, Vec3(1, 1, 1), true}};
  EXPECT_EQ(dataset_text(flagged, {"c"}), "# c\npoint,x,y,z,bx,by,bz,overflow\n0,1,2,3,4,5,6,0\n1,7,8,9,1,1,1,1\n");
  const std::vector<Sample> readings{{Vec3(1, 2, 3), 5, std::nullopt, false}};
  EXPECT_EQ(dataset_text(readings), "point,x,y,z\n5,1,2,3\n");
}

// Every double reads back with the same bits, also those that %.9g or %.10g rounded.
TEST_F(DatasetFileTest, AwkwardDoublesReadBackBitForBit) {
  const double awkward[] = {0.1 + 0.2, 1e-300, 123456.789012345678, -2.2250738585072014e-308, 1.0 / 3.0, -0.0};
  std::vector<Sample> in;
  for (int i = 0; i < 6; ++i)
    in.push_back({Vec3(awkward[i], awkward[(i + 1) % 6], awkward[(i + 2) % 6]), i,
                  Vec3(awkward[(i + 3) % 6], awkward[(i + 4) % 6], awkward[(i + 5) % 6]), false});
  const std::string p = (dir_ / DatasetFile::kFileName).string();
  write_dataset(p, in);
  const auto out = read_dataset(p);
  ASSERT_EQ(out.size(), in.size());
  const auto same_bits = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  for (std::size_t i = 0; i < in.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(same_bits(out[i].reading_ut(k), in[i].reading_ut(k))) << i << " " << k;
      EXPECT_TRUE(same_bits((*out[i].applied_ut)(k), (*in[i].applied_ut)(k))) << i << " " << k;
    }
  }
}

// Both forms written before: the sequencer's (no overflow column, %.9g) and the report's
// (overflow column, %.10g, comments).
TEST_F(DatasetFileTest, ReadsTheOlderFormsOfTheFile) {
  const auto seq = read_dataset(write("point,x,y,z,bx,by,bz\n3,1.23456789,-2,3,0,0,60\n"));
  ASSERT_EQ(seq.size(), 1u);
  EXPECT_EQ(seq[0].point, 3);
  EXPECT_EQ(seq[0].reading_ut, Vec3(1.23456789, -2, 3));
  EXPECT_EQ(*seq[0].applied_ut, Vec3(0, 0, 60));
  const auto rep = read_dataset(write("# helmcal\npoint,x,y,z,bx,by,bz,overflow\n4,1.234567891,2,3,4,5,6,1\n"));
  ASSERT_EQ(rep.size(), 1u);
  EXPECT_EQ(rep[0].reading_ut(0), 1.234567891);
  EXPECT_TRUE(rep[0].overflow);
}

// A row cut short (a file copied while written) is refused naming its line, not read as zeros.
TEST_F(DatasetFileTest, ATornRowIsRefused) {
  const std::string p = (dir_ / "d.csv").string();
  EXPECT_NE(error_of("point,x,y,z,bx,by,bz\n0,1,2,3,4,5,6\n1,1,2,3,4\n").find(p + ":3: expected 7 fields"),
            std::string::npos);
}

}  // namespace
}  // namespace helmcal::runfolder

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "report/dataset_csv.hpp"

namespace helmcal::report {
namespace {

namespace fs = std::filesystem;
using calibration::Sample;
using calibration::Vec3;

class DatasetCsv : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("helmcal_csv_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text) {
    const std::string p = (dir_ / "d.csv").string();
    std::ofstream(p) << text;
    return p;
  }
  std::string error_of(const std::string& text) {
    const std::string p = write(text);
    try {
      read_dataset_csv(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(DatasetCsv, ColumnsInAnyOrderCommentsAndExtrasTolerated) {
  const auto s = read_dataset_csv(write(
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

TEST_F(DatasetCsv, AppliedFieldRead) {
  const auto s = read_dataset_csv(write("x,y,z,bx,by,bz\n1,2,3,4,5,6\n"));
  ASSERT_TRUE(s[0].applied_ut);
  EXPECT_EQ(*s[0].applied_ut, Vec3(4, 5, 6));
}

TEST_F(DatasetCsv, BadInputNamesFileLineAndWhatToDo) {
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
  EXPECT_THROW(read_dataset_csv((dir_ / "missing.csv").string()), InputError);
}

TEST_F(DatasetCsv, WriteThenReadRoundTrips) {
  std::vector<Sample> in{{Vec3(1.25, -2.5, 60.125), 3, Vec3(0, 0, 60), false},
                         {Vec3(0.1, 0.2, 0.3), 4, Vec3(1, 2, 3), true}};
  const std::string p = (dir_ / "w.csv").string();
  write_dataset_csv(p, in, {"helmcal test", "field_ut = 60"});
  std::ifstream f(p);
  std::string first;
  std::getline(f, first);
  EXPECT_EQ(first, "# helmcal test");
  const auto out = read_dataset_csv(p);
  ASSERT_EQ(out.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(out[i].reading_ut, in[i].reading_ut);
    EXPECT_EQ(out[i].point, in[i].point);
    EXPECT_EQ(*out[i].applied_ut, *in[i].applied_ut);
    EXPECT_EQ(out[i].overflow, in[i].overflow);
  }
}

}  // namespace
}  // namespace helmcal::report

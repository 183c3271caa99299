// `helmcal apply` as an operator runs it: the real executable in a subprocess.
#include <gtest/gtest.h>

#include <filesystem>

#include "calibration/inverse_model.hpp"
#include "runfolder/calibration_file.hpp"
#include "tests/report/report_test_support.hpp"

namespace helmcal::report {
namespace {

namespace fs = std::filesystem;

class ApplyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    report_ = test::simulated_report(test::simulated_samples(40, 0.15));
    runfolder::write_calibration_json((dir_.path() / "calibration.json").string(), report_);
  }
  test_support::RunResult apply(const std::string& args) {
    return test_support::run_shell(std::string(HELMCAL_BINARY) + " apply " +
                             test::quoted(dir_.path() / "calibration.json") + " " + args);
  }
  test::TempDir dir_{"apply-cli"};
  calibration::CalibrationReport report_;
};

TEST_F(ApplyCli, WritesTheCorrectedFileOrStdout) {
  test::write_text(dir_.path() / "data.csv", "point,x,y,z\n0,-20,30,40\n1,55,-3,7\n");
  const auto to_file = apply(test::quoted(dir_.path() / "data.csv") + " --out " +
                             test::quoted(dir_.path() / "out.csv"));
  ASSERT_EQ(to_file.exit_code, 0) << to_file.output;
  const std::string written = test::read_text(dir_.path() / "out.csv");
  const auto rows = test::data_rows(written);
  ASSERT_EQ(rows.size(), 3u);
  const calibration::Vec3 expected =
      calibration::correct(report_.fit.constants, calibration::Vec3(55, -3, 7) / 60.0) * 60.0;
  EXPECT_NEAR(std::stod(rows[2][5]), expected.y(), 1e-6);
  EXPECT_NEAR(std::stod(rows[2][7]), expected.norm(), 1e-6);
  const auto to_stdout = apply(test::quoted(dir_.path() / "data.csv"));
  ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.output;
  EXPECT_EQ(to_stdout.output, written);
}

TEST_F(ApplyCli, BadInputExitsTwoAndWritesNothing) {
  test::write_text(dir_.path() / "bad.csv", "x,y,z\n1,2,3\n4,five,6\n");
  const auto bad = apply(test::quoted(dir_.path() / "bad.csv") + " --out " +
                         test::quoted(dir_.path() / "out.csv"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("bad.csv:3: column 'y': 'five' is not a number"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir_.path() / "out.csv"));
  const auto missing = apply(test::quoted(dir_.path() / "nope.csv"));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("nope.csv: cannot open"), std::string::npos) << missing.output;
  test::write_text(dir_.path() / "broken.json", "{\"field_ut\": 60}");
  const auto broken = test_support::run_shell(std::string(HELMCAL_BINARY) + " apply " +
                                        test::quoted(dir_.path() / "broken.json") + " " +
                                        test::quoted(dir_.path() / "bad.csv"));
  EXPECT_EQ(broken.exit_code, 2) << broken.output;
  EXPECT_NE(broken.output.find("broken.json"), std::string::npos) << broken.output;
}

}  // namespace
}  // namespace helmcal::report

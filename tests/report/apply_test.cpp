#include "report/apply_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "calibration/inverse_model.hpp"
#include "common/error.hpp"
#include "report/calibration_json.hpp"
#include "report_test_support.hpp"

namespace helmcal::report {
namespace {

namespace fs = std::filesystem;

std::vector<std::vector<std::string>> data_rows(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

TEST(ApplyCsv, AddsCorrectedColumnsAndKeepsTheRest) {
  const auto k = calibration::Constants::paper_table1();
  std::istringstream in("# gain 1090 LSB/Ga\nz,note,x,y\n10.5,a,-30.25,44\n-60,b,0,0\n");
  const std::string out = apply_calibration_csv(k, 60.0, in, "d.csv", "c.json");
  EXPECT_NE(out.find("# gain 1090 LSB/Ga"), std::string::npos);
  const auto rows = data_rows(out);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"z", "note", "x", "y", "x_corrected", "y_corrected",
                                               "z_corrected", "magnitude"}));
  const calibration::Vec3 raw[2] = {{-30.25, 44, 10.5}, {0, 0, -60}};
  for (int r = 0; r < 2; ++r) {
    ASSERT_EQ(rows[r + 1].size(), 8u);
    EXPECT_EQ(rows[r + 1][1], r == 0 ? "a" : "b");
    const calibration::Vec3 expected = calibration::correct(k, raw[r] / 60.0) * 60.0;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::stod(rows[r + 1][4 + a]), expected[a], 1e-6);
    EXPECT_NEAR(std::stod(rows[r + 1][7]), expected.norm(), 1e-6);
  }
}

void expect_input_error(const std::string& csv, const std::string& fragment) {
  std::istringstream in(csv);
  try {
    apply_calibration_csv(calibration::Constants::identity(), 60.0, in, "d.csv", "c.json");
    ADD_FAILURE() << "no InputError for: " << csv;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ApplyCsv, BadInputNamesFileLineAndWhatToDo) {
  expect_input_error("x,z\n1,2\n", "d.csv:1: missing column 'y'");
  expect_input_error("# c\nx,y,z\n1,2,3\n1,2,abc\n", "d.csv:4: column 'z': 'abc' is not a number");
  expect_input_error("x,y,z\n1,2,3\n1,2\n", "d.csv:3: expected 3 fields as in the header, found 2");
  expect_input_error("", "d.csv: the file is empty");
  expect_input_error("x,y,z\n", "d.csv: no data rows");
  expect_input_error("x,y,z,x_corrected\n1,2,3,4\n", "looks corrected already");
}

TEST(ApplyCsv, NonFiniteReadingGivesNan) {
  std::istringstream in("x,y,z\nnan,1,2\n");
  const auto rows = data_rows(apply_calibration_csv(calibration::Constants::identity(), 60.0, in, "d", "c"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][3], "nan");
  EXPECT_EQ(rows[1][6], "nan");
}

class ApplyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    report_ = test::simulated_report(test::simulated_samples(40, 0.15));
    write_calibration_json((dir_.path() / "calibration.json").string(), report_);
  }
  test::CommandResult apply(const std::string& args) {
    return test::run_command(std::string(HELMCAL_BINARY) + " apply " +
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
  const auto rows = data_rows(written);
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
  const auto broken = test::run_command(std::string(HELMCAL_BINARY) + " apply " +
                                        test::quoted(dir_.path() / "broken.json") + " " +
                                        test::quoted(dir_.path() / "bad.csv"));
  EXPECT_EQ(broken.exit_code, 2) << broken.output;
  EXPECT_NE(broken.output.find("broken.json"), std::string::npos) << broken.output;
}

}  // namespace
}  // namespace helmcal::report

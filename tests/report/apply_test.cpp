#include "report/apply_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "calibration/inverse_model.hpp"
#include "common/error.hpp"
#include "tests/report/report_test_support.hpp"

namespace helmcal::report {
namespace {

TEST(ApplyCsv, AddsCorrectedColumnsAndKeepsTheRest) {
  const auto k = calibration::Constants::paper_table1();
  std::istringstream in("# gain 1090 LSB/Ga\nz,note,x,y\n10.5,a,-30.25,44\n-60,b,0,0\n");
  const std::string out = apply_calibration_csv(k, 60.0, in, "d.csv", "c.json");
  EXPECT_NE(out.find("# gain 1090 LSB/Ga"), std::string::npos);
  const auto rows = test::data_rows(out);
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
  const auto rows = test::data_rows(apply_calibration_csv(calibration::Constants::identity(), 60.0, in, "d", "c"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][3], "nan");
  EXPECT_EQ(rows[1][6], "nan");
}

}  // namespace
}  // namespace helmcal::report

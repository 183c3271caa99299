// `helmcal calibrate --method`, `helmcal apply --method vector | --force` and calibration.h's
// helmcal_apply_vector(), as an operator runs them: the real executable in a subprocess.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>

#include "calibration/inverse_model.hpp"
#include "calibration/sphere_points.hpp"
#include "report/c_header.hpp"
#include "runfolder/calibration_file.hpp"
#include "tests/report/report_test_support.hpp"

namespace helmcal::report {
namespace {

namespace fs = std::filesystem;
using calibration::Vec3;

// The Table I sensor mounted 1.7 deg about an oblique axis: it reads R^T b for the fixture-frame
// field b, and the rows carry b as bx,by,bz.
std::vector<calibration::Sample> mounted_samples() {
  calibration::testing::SimulationSpec spec;
  spec.mounting = Eigen::AngleAxisd(1.7 * std::numbers::pi / 180.0, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  spec.seed = 5;
  return calibration::testing::simulate(spec);  // 200 points, 4 samples each, 0.15 uT noise, 60 uT
}

class VectorMethodCli : public ::testing::Test {
 protected:
  void SetUp() override { test::write_text(dir_.path() / "data.csv", test::dataset_csv(mounted_samples())); }
  test_support::RunResult helmcal(const std::string& args) {
    return test_support::run_shell(std::string(HELMCAL_BINARY) + " " + args);
  }
  std::string path(const char* name) const { return test::quoted(dir_.path() / name); }
  test::TempDir dir_{"vector-cli"};
};

TEST_F(VectorMethodCli, MethodAllWritesTheThreeMethodsAndKeepsTheScalarKeys) {
  const auto r = helmcal("calibrate " + path("data.csv") + " --method all --out " + path("cal"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto cal = runfolder::read_calibration_json((dir_.path() / "cal" / "calibration.json").string());
  ASSERT_TRUE(cal.vector.has_value());
  ASSERT_TRUE(cal.ellipsoid.has_value());
  EXPECT_NEAR(cal.vector->rotation_angle_deg, 1.7, 0.05);
  EXPECT_TRUE(cal.vector->verdict.accepted);
  EXPECT_LT(cal.vector->metrics.heading_max_deg, 0.35);
  ASSERT_TRUE(cal.heading_after.has_value());
  EXPECT_GT(cal.heading_after->max_deg, 2.0);  // the scalar fit cannot see the mounting
  EXPECT_GT(cal.ellipsoid->metrics.std_ut, cal.after.std_ut);
  EXPECT_NE(r.output.find("vector method"), std::string::npos) << r.output;
  // One cross-validation line per method, and each method's block in the file.
  int lines = 0;
  for (auto at = r.output.find("held-out rms "); at != std::string::npos;
       at = r.output.find("held-out rms ", at + 1))
    ++lines;
  EXPECT_EQ(lines, 3) << r.output;
  EXPECT_NE(r.output.find("(in-sample "), std::string::npos) << r.output;
  ASSERT_TRUE(cal.cross_validation && cal.vector->cross_validation && cal.ellipsoid->cross_validation);
  EXPECT_EQ(cal.vector->cross_validation->residuals, 3 * 200);
  EXPECT_FALSE(cal.cross_validation->overfit);
}

TEST_F(VectorMethodCli, VectorWithoutTheAppliedColumnsExitsTwoAndNamesThem) {
  std::string csv = "x,y,z\n";
  for (const Vec3& u : calibration::equal_area_points(40))
    csv += std::to_string(60 * u.x()) + "," + std::to_string(60 * u.y()) + "," + std::to_string(60 * u.z()) + "\n";
  test::write_text(dir_.path() / "xyz.csv", csv);
  const auto r = helmcal("calibrate " + path("xyz.csv") + " --method vector --out " + path("cal"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bx,by,bz"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_.path() / "cal" / "calibration.json"));
}

TEST_F(VectorMethodCli, CHeaderApplyVectorMatchesHelmcalApplyToAMicroteslaMillionth) {
  ASSERT_EQ(helmcal("calibrate " + path("data.csv") + " --method vector --out " + path("cal")).exit_code, 0);
  const fs::path json = dir_.path() / "cal" / "calibration.json";
  const auto cal = runfolder::read_calibration_json(json.string());
  ASSERT_TRUE(cal.vector.has_value());
  const auto applied = helmcal("apply " + test::quoted(json) + " " + path("data.csv") +
                               " --method vector --out " + path("fixture.csv"));
  ASSERT_EQ(applied.exit_code, 0) << applied.output;
  const auto rows = test::data_rows(test::read_text(dir_.path() / "fixture.csv"));
  ASSERT_EQ(rows.size(), 801u);  // header + 800 samples

  test::write_text(dir_.path() / "calibration.h", c_header(cal.fit.constants, cal.field_ut, {}, &*cal.vector));
  test::write_text(dir_.path() / "main.c",
                   "#include <stdio.h>\n#include \"calibration.h\"\n"
                   "int main(void) {\n  double in[3], out[3];\n"
                   "  while (scanf(\"%lf %lf %lf\", &in[0], &in[1], &in[2]) == 3) {\n"
                   "    helmcal_apply_vector(in, out);\n"
                   "    printf(\"%.17g %.17g %.17g\\n\", out[0], out[1], out[2]);\n  }\n  return 0;\n}\n");
  const auto compile = test_support::run_shell("cc -std=c99 -Wall -Wextra -pedantic -Werror -O2 -o " +
                                         path("apply_vector") + " " + path("main.c") + " -lm");
  ASSERT_EQ(compile.exit_code, 0) << compile.output;
  std::ostringstream input;
  for (std::size_t i = 1; i < rows.size(); ++i) input << rows[i][1] << " " << rows[i][2] << " " << rows[i][3] << "\n";
  test::write_text(dir_.path() / "in.txt", input.str());
  const auto run = test_support::run_shell(path("apply_vector") + " < " + path("in.txt"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::istringstream out(run.output);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    Vec3 c;
    ASSERT_TRUE(out >> c.x() >> c.y() >> c.z()) << "row " << i;
    const Vec3 h(std::stod(rows[i][7]), std::stod(rows[i][8]), std::stod(rows[i][9]));
    EXPECT_LE((c - h).cwiseAbs().maxCoeff(), 1e-6) << "row " << i;
  }
}

TEST_F(VectorMethodCli, ApplyRefusesARejectedCalibrationUnlessForced) {
  calibration::CalibrationReport rejected = test::simulated_report(test::simulated_samples(40, 0.15));
  rejected.verdict.accepted = false;
  rejected.verdict.reasons = {"a reason the test made up"};
  runfolder::write_calibration_json((dir_.path() / "rejected.json").string(), rejected);
  const auto refused = helmcal("apply " + path("rejected.json") + " " + path("data.csv") + " --out " + path("out.csv"));
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--force"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("a reason the test made up"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir_.path() / "out.csv"));
  const auto forced = helmcal("apply " + path("rejected.json") + " " + path("data.csv") +
                              " --force --out " + path("out.csv"));
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_TRUE(fs::exists(dir_.path() / "out.csv"));
  // And --method vector on a scalar-only calibration says how to make one.
  const auto no_vector = helmcal("apply " + path("rejected.json") + " " + path("data.csv") + " --method vector");
  EXPECT_EQ(no_vector.exit_code, 2);
  EXPECT_NE(no_vector.output.find("--method vector"), std::string::npos) << no_vector.output;
}

}  // namespace
}  // namespace helmcal::report

// `helmcal calibrate` as an operator runs it: the real executable in a subprocess.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/calibration/simulated_data.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::calibration {
namespace {

namespace fs = std::filesystem;

using Outcome = test_support::RunResult;

Outcome run(const std::string& args) { return test_support::run_app("calibrate", args); }

class CalibrateCli : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(dir_ / "out"); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string good_csv(const std::string& name, int points = 200, double field_ut = 60.0) {
    testing::SimulationSpec spec;
    spec.points = points;
    spec.field_ut = field_ut;
    std::string text = "# simulated Table I sensor, 60 uT\nz,point,y,x,bx,by,bz,comment\n";
    char line[256];
    for (const Sample& s : testing::simulate(spec)) {
      std::snprintf(line, sizeof line, "%.6f,%ld,%.6f,%.6f,%.6f,%.6f,%.6f,ok\n", s.reading_ut.z(),
                    s.point, s.reading_ut.y(), s.reading_ut.x(), s.applied_ut->x(),
                    s.applied_ut->y(), s.applied_ut->z());
      text += line;
    }
    return write(name, text);
  }
  std::string out() const { return (dir_ / "out").string(); }
  bool json_written() const { return fs::exists(dir_ / "out" / "calibration.json"); }
  std::string json() const {
    std::ifstream in(dir_ / "out" / "calibration.json");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  test_support::TempDir scratch_{"calibrate-cli"};
  fs::path dir_ = scratch_.path();
};

TEST_F(CalibrateCli, GoodDataIsAcceptedAndWritten) {
  const Outcome o = run(good_csv("d.csv") + " --field-ut 60 --out " + out());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("ACCEPTED"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("noise floor"), std::string::npos);
  ASSERT_TRUE(json_written());
  const std::string j = json();
  for (const char* key : {"\"field_ut\"", "\"solver\"", "\"constants\"", "\"sigma\"",
                          "\"metrics\"", "\"noise_floor_ut\"", "\"accepted\": true", "\"reasons\"",
                          "\"history\"", "\"correlation\"", "\"heading\"", "\"noise_source\""})
    EXPECT_NE(j.find(key), std::string::npos) << key;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_ / "out"))
    EXPECT_EQ(e.path().filename(), "calibration.json");  // no temp file left behind
  // Where the field and the start came from, in the file and in the output.
  EXPECT_NE(j.find("\"field_source\": \"option\""), std::string::npos) << j.substr(0, 400);
  EXPECT_EQ(j.find("\"field_igrf\""), std::string::npos);
  EXPECT_NE(j.find("\"start_method\": \"ellipsoid\""), std::string::npos) << j.substr(0, 400);
  EXPECT_NE(o.output.find("field: 60.000 uT, field_source option (--field-ut)"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("start: closed-form ellipsoid fit (start_method ellipsoid)"), std::string::npos)
      << o.output;
}

TEST_F(CalibrateCli, RejectedFitStillWritesTheFileAndExitsOne) {
  // Claiming a 0.01 uT sensor makes the honest residual 15x the floor.
  const Outcome o = run(good_csv("d.csv") + " --noise-ut 0.01 --out " + out());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("noise floor"), std::string::npos) << o.output;
  ASSERT_TRUE(json_written());
  EXPECT_NE(json().find("\"accepted\": false"), std::string::npos);
}

TEST_F(CalibrateCli, SgdSolverRuns) {
  const Outcome o = run(good_csv("d.csv") + " --solver sgd --epochs 20000 --out " + out());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(json().find("\"name\": \"sgd\""), std::string::npos);
}

// A recording in the Earth's field: the magnitude from IGRF-14 at the place and date (Bratislava,
// mid-2025: about 49 uT), printed with the value used.
TEST_F(CalibrateCli, TheFieldMagnitudeFromIgrf) {
  const Outcome o = run(good_csv("d.csv", 200, 49.0) + " --field-igrf 48.15,17.11,0.14,2025-06-01 --out " + out());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  const std::size_t at = o.output.find("field magnitude ");
  ASSERT_NE(at, std::string::npos) << o.output;
  EXPECT_NE(o.output.find("uT from IGRF-14"), std::string::npos) << o.output;
  const double used = std::stod(o.output.substr(at + 16));
  EXPECT_GT(used, 47.0);
  EXPECT_LT(used, 51.0);
  EXPECT_NE(json().find("\"field_ut\": " + o.output.substr(at + 16, 4)), std::string::npos);
  const std::string j = json();
  EXPECT_NE(j.find("\"field_source\": \"igrf\""), std::string::npos) << j.substr(0, 600);
  EXPECT_NE(j.find("\"date\": \"2025-06-01\""), std::string::npos) << j.substr(0, 600);
  EXPECT_NE(j.find("\"latitude_deg\": 48.15"), std::string::npos) << j.substr(0, 600);
  EXPECT_NE(j.find("\"altitude_km\": 0.14"), std::string::npos) << j.substr(0, 600);
  EXPECT_NE(o.output.find("field_source igrf (IGRF-14 at 48.1500 deg N, 17.1100 deg E, 0.140 km, 2025-06-01)"),
            std::string::npos) << o.output;
  // A decimal year gives the same place's field.
  EXPECT_EQ(run(good_csv("d.csv", 200, 49.0) + " --field-igrf 48.15,17.11,0.14,2025.4 --out " + out()).exit_code, 0);
}

TEST_F(CalibrateCli, TheFieldTwiceOrABadPlaceIsBadInput) {
  const std::string d = good_csv("d.csv");
  auto bad = [&](const std::string& args, const std::string& message) {
    const Outcome o = run(d + " " + args + " --out " + out());
    EXPECT_EQ(o.exit_code, 2) << args << "\n" << o.output;
    EXPECT_NE(o.output.find(message), std::string::npos) << "wanted: " << message << "\ngot: " << o.output;
    EXPECT_FALSE(json_written());
  };
  bad("--field-ut 60 --field-igrf 48,17,0,2025-06-01", "give one");
  bad("--field-igrf 91,17,0,2025-06-01", "latitude outside");
  bad("--field-igrf 48,17,0", "3 fields, not 4");
  bad("--field-igrf 48,east,0,2025-06-01", "longitude 'east' is not a number");
  bad("--field-igrf 48,17,140,1850", "outside IGRF-14");
  bad("--field-igrf 48,17,0,2025-13-45", "not a UTC time");
}

void expect_bad_input(const Outcome& o, const std::string& message, bool written) {
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find(message), std::string::npos) << "wanted: " << message << "\ngot: " << o.output;
  EXPECT_FALSE(written);
}

TEST_F(CalibrateCli, MissingColumnIsNamed) {
  const std::string p = write("m.csv", "# c\nx,y,point\n1,2,3\n");
  expect_bad_input(run(p + " --out " + out()), p + ":2: missing column 'z'", json_written());
}

TEST_F(CalibrateCli, BadNumberGivesFileLineAndText) {
  const std::string p = write("b.csv", "x,y,z\n1,2,3\n# comment\n4,5x,6\n");
  expect_bad_input(run(p + " --out " + out()), p + ":4: column 'y': '5x' is not a number",
                   json_written());
}

TEST_F(CalibrateCli, FewerPointsThanParameters) {
  const Outcome o = run(good_csv("f.csv", 10) + " --out " + out());
  expect_bad_input(o, "10 distinct points, fewer than the 13", json_written());
}

TEST_F(CalibrateCli, EmptyFile) {
  const std::string p = write("e.csv", "# only a comment\n\n");
  expect_bad_input(run(p + " --out " + out()), p + ": the file is empty", json_written());
  const std::string h = write("h.csv", "x,y,z\n");
  expect_bad_input(run(h + " --out " + out()), h + ": the file has a header but no data rows",
                   json_written());
}

TEST_F(CalibrateCli, MissingFileAndBadOptions) {
  expect_bad_input(run((dir_ / "nope.csv").string() + " --out " + out()), "cannot open",
                   json_written());
  const std::string p = good_csv("d.csv");
  expect_bad_input(run(p + " --field-ut -5 --out " + out()), "--field-ut must be a positive",
                   json_written());
  expect_bad_input(run(p + " --solver adam --out " + out()), "--solver", json_written());
  expect_bad_input(run(p + " --noise-ut 0 --out " + out()), "--noise-ut must be", json_written());
  expect_bad_input(run(p + " --epochs 0 --solver sgd --out " + out()), "--epochs", json_written());
}

}  // namespace
}  // namespace helmcal::calibration

// The bad-input corpus (tests/data/bad) through the real executable: every broken lab config and
// data file is refused with exit code 2 and a message naming the file (and line) and the problem
// (its sidecar *.expected lists fragments that must all appear), and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "tests/support/subprocess.hpp"

namespace {

namespace fs = std::filesystem;
using helmcal::test_support::run_helmcal;
using helmcal::test_support::TempDir;

// The non-empty lines of a sidecar *.expected file: message fragments that must all appear.
std::vector<std::string> expected_fragments(const fs::path& expect_file) {
  std::vector<std::string> lines;
  std::istringstream in(helmcal::test_support::read_text(expect_file));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

const fs::path kBad = fs::path(HELMCAL_SOURCE_DIR) / "tests/data/bad";

std::vector<fs::path> files_in(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

void expect_refused(const helmcal::test_support::RunResult& r, const fs::path& expect_file) {
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.status.code, 2) << r.output;
  for (const std::string& fragment : expected_fragments(expect_file))
    EXPECT_NE(r.output.find(fragment), std::string::npos) << "missing '" << fragment << "' in:\n" << r.output;
}

TEST(BadInput, CorpusIsComplete) {
  // Every bad file has its expected message, so none is checked for "some error" only.
  for (const char* sub : {"configs", "data"}) {
    for (const auto& e : fs::directory_iterator(kBad / sub)) {
      if (e.path().extension() == ".expected") continue;
      fs::path expect = e.path();
      expect.replace_extension(".expected");
      EXPECT_TRUE(fs::exists(expect)) << e.path() << " has no " << expect.filename();
    }
  }
  EXPECT_GE(files_in(kBad / "configs", ".yaml").size(), 10u);
  EXPECT_GE(files_in(kBad / "data", ".csv").size(), 5u);
}

TEST(BadInput, ValidateRefusesEveryBrokenLabConfig) {
  const fs::path procedure = fs::path(HELMCAL_SOURCE_DIR) / "procedures/quick-check.yaml";
  for (const fs::path& config : files_in(kBad / "configs", ".yaml")) {
    SCOPED_TRACE(config.filename().string());
    TempDir cwd("validate");
    const auto r = run_helmcal({"validate", procedure.string(), "--config", config.string()}, cwd.path());
    fs::path expect = config;
    expect_refused(r, expect.replace_extension(".expected"));
    EXPECT_TRUE(cwd.entries().empty()) << "validate wrote into its working folder";
  }
}

TEST(BadInput, CalibrateRefusesEveryBrokenDataFile) {
  for (const fs::path& data : files_in(kBad / "data", ".csv")) {
    SCOPED_TRACE(data.filename().string());
    TempDir cwd("calibrate");
    const auto r = run_helmcal({"calibrate", data.string(), "--out", (cwd.path() / "out").string()}, cwd.path());
    fs::path expect = data;
    expect_refused(r, expect.replace_extension(".expected"));
    EXPECT_TRUE(cwd.entries().empty()) << "calibrate created its output folder for bad input";
  }
}

// A calibration.json made by the real `helmcal calibrate` from a clean synthetic sphere.
fs::path make_calibration(const TempDir& dir) {
  const fs::path csv = dir.path() / "good.csv";
  std::ofstream out(csv);
  out << "point,x,y,z\n";
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(1.0 - z * z);
    const double phi = i * 2.399963229728653;
    out << i << "," << 60 * r * std::cos(phi) + 1.0 + noise(rng) << "," << 60 * r * std::sin(phi) - 2.0 + noise(rng)
        << "," << 60 * z * 1.02 + noise(rng) << "\n";
  }
  out.close();
  const auto r = run_helmcal({"calibrate", csv.string(), "--out", (dir.path() / "cal").string()}, dir.path());
  EXPECT_NE(r.status.code, 2) << r.output;
  return dir.path() / "cal" / "calibration.json";
}

TEST(BadInput, ApplyRefusesEveryBrokenDataFile) {
  TempDir work("apply");
  const fs::path calibration = make_calibration(work);
  ASSERT_TRUE(fs::exists(calibration));
  int cases = 0;
  for (const fs::path& data : files_in(kBad / "data", ".csv")) {
    fs::path expect = data;
    expect.replace_extension(".apply.expected");  // apply reads only x,y,z: not every file is bad for it
    if (!fs::exists(expect)) continue;
    ++cases;
    SCOPED_TRACE(data.filename().string());
    const fs::path out = work.path() / "corrected.csv";
    const auto r = run_helmcal({"apply", calibration.string(), data.string(), "--out", out.string()}, work.path());
    expect_refused(r, expect);
    EXPECT_FALSE(fs::exists(out)) << "apply wrote a file for bad input";
  }
  EXPECT_GE(cases, 4);
}

TEST(BadInput, ApplyRefusesABrokenCalibrationFile) {
  TempDir work("apply-cal");
  const fs::path calibration = work.path() / "calibration.json";
  std::ofstream(calibration) << "{\"constants\": [1, 2";
  const fs::path data = kBad / "../../../fuzz/corpus/dataset_csv/minimal";
  const fs::path out = work.path() / "corrected.csv";
  const auto r = run_helmcal({"apply", calibration.string(), data.string(), "--out", out.string()}, work.path());
  EXPECT_EQ(r.status.code, 2) << r.output;
  EXPECT_NE(r.output.find("calibration.json"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

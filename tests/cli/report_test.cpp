// `helmcal report` as an operator runs it: the real executable in a subprocess, on a folder that
// `helmcal calibrate` could have written (calibration.json and dataset.csv).
#include <gtest/gtest.h>

#include <filesystem>

#include "runfolder/calibration_file.hpp"
#include "runfolder/dataset_file.hpp"
#include "tests/report/report_test_support.hpp"

namespace helmcal::report {
namespace {

namespace fs = std::filesystem;

TEST(ReportCli, RemakesTheReportAndRejectsAMissingFolder) {
  test::TempDir dir("report-cli");
  const auto samples = test::simulated_samples(200, 0.15);
  runfolder::write_calibration_json((dir.path() / "calibration.json").string(), test::simulated_report(samples));
  runfolder::write_dataset((dir.path() / "dataset.csv").string(), samples);
  const auto ok = test_support::run_shell(std::string(HELMCAL_BINARY) + " report " + test::quoted(dir.path()));
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_TRUE(fs::exists(dir.path() / "report.html"));
  const auto missing = test_support::run_shell(std::string(HELMCAL_BINARY) + " report " +
                                         test::quoted(dir.path() / "no-such-run"));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("no-such-run: not a folder"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace helmcal::report

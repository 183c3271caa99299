#include "report/run_report.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdlib>

#include "runfolder/calibration_file.hpp"
#include "runfolder/dataset_file.hpp"
#include "runfolder/earth_field_file.hpp"
#include "runfolder/run_file.hpp"
#include "report_test_support.hpp"

namespace helmcal::report {
namespace {

namespace fs = std::filesystem;

// run.json and earth_field.json as the sequencer writes them: through their run-folder types.
runfolder::RunFile run_file(const std::string& outcome = "done", const std::string& reason = "") {
  runfolder::RunFile r;
  r.procedure = {"skcube-fm", "procedures/paper.yaml", "ab12"};
  r.config = {"config/simulated.yaml", "cd34"};
  r.simulated = true;
  r.metadata = {"skcube-fm", "skCUBE", "HMC5883L", "T. K."};
  r.instruments = {{"supply", "simulated Modbus TCP 127.0.0.1", std::nullopt}, {"sensor", "/dev/pts/7", "HMC5883L"}};
  r.started = "2026-12-12T15:00:00Z";
  r.ended = "2026-12-12T15:20:00Z";
  r.outcome = outcome;
  r.reason = reason;
  r.software.version = "0.1.0";
  return r;
}

runfolder::EarthFieldFile earth_field_file() {
  runfolder::EarthFieldFile e;
  e.earth_field_ut = {20.1, -1.2, -43.9};
  e.earth_field_sigma_ut = {0.05, 0.05, 0.05};
  e.coil_matrix_ut_per_a << 101.2, 0.3, -0.1, 0.2, 99.8, 0.4, -0.3, 0.1, 100.5;
  e.configured_matrix_ut_per_a = calibration::Mat3::Identity() * 100.0;
  e.matrix_used = "estimated";
  e.verification.push_back({{60, 0, 0}, {60.05, 0.02, -0.01}, {0.05, 0.02, -0.01}, {0.6, 0.01, 0.44}});
  e.max_verification_error_ut = 0.055;
  e.checks.push_back({"coil matrix within 5 % of configured", true, "1.2 %"});
  e.time = "2026-12-12T15:02:00Z";
  return e;
}

// A whole run folder as the sequencer leaves it, from the simulated paper sensor.
void make_run_folder(const fs::path& dir, bool accepted = true) {
  const auto samples = test::simulated_samples(200, 0.15);
  auto result = test::simulated_report(samples);
  if (!accepted) {
    result.verdict.accepted = false;
    result.verdict.reasons = {"residual 9.1 times the noise floor: check the fixture"};
  }
  runfolder::write_calibration_json((dir / "calibration.json").string(), result);
  runfolder::write_dataset((dir / "dataset.csv").string(), samples);
  test::write_text(dir / "run.json", runfolder::file_text(run_file()));
  test::write_text(dir / "earth_field.json", runfolder::file_text(earth_field_file()));
}

const std::vector<std::string> kFigures = {"learning.svg",          "learning_std.svg",
                                           "error_map_before.svg",  "error_map_after.svg",
                                           "residual_histogram.svg", "heading_error.svg",
                                           "heading_worst_case.svg"};

TEST(RunReport, WritesHtmlFiguresAndHeaderForACompleteRun) {
  test::TempDir dir("run-report");
  make_run_folder(dir.path());
  write_run_report(dir.path().string());
  for (const auto& f : kFigures) {
    const fs::path p = dir.path() / "figures" / f;
    ASSERT_TRUE(fs::exists(p)) << f;
    EXPECT_GT(fs::file_size(p), 2000u) << f;
    EXPECT_EQ(test::xml_problems(p), "") << f;
  }
  const std::string html = test::read_text(dir.path() / "report.html");
  // The verdict comes before everything else a reader scrolls to.
  const auto verdict = html.find("ACCEPTED");
  ASSERT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, html.find("<h2>"));
  for (const char* text : {"skCUBE", "HMC5883L", "procedures/paper.yaml", "Table I", "O<sub>yx</sub>",
                           "peak-to-peak (µT)", "Coil matrix K, measured (µT/A)", "20.100",
                           "71.9°", "<svg", "T. K.", "SIMULATED LAB", "cd34"}) {
    EXPECT_NE(html.find(text), std::string::npos) << text;
  }
  // Self-contained: no scripts, nothing fetched from elsewhere.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  const std::string header = test::read_text(dir.path() / "calibration.h");
  EXPECT_NE(header.find("helmcal_correct_ut"), std::string::npos);
  EXPECT_NE(header.find("skCUBE"), std::string::npos);
  // Nothing temporary left behind.
  for (const auto& e : fs::recursive_directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST(RunReport, RejectedCalibrationShowsTheReason) {
  test::TempDir dir("run-report-rejected");
  make_run_folder(dir.path(), false);
  write_run_report(dir.path().string());
  const std::string html = test::read_text(dir.path() / "report.html");
  const auto verdict = html.find("REJECTED");
  ASSERT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, html.find("<h2>"));
  EXPECT_NE(html.find("residual 9.1 times the noise floor"), std::string::npos);
  EXPECT_EQ(html.find("ACCEPTED"), std::string::npos);
}

TEST(RunReport, FailedPartialRunSaysWhatIsMissing) {
  test::TempDir dir("run-report-partial");
  test::write_text(dir.path() / "run.json",
                   runfolder::file_text(run_file("failed", "coil supply: no answer on 127.0.0.1:1502")));
  test::write_text(dir.path() / "earth_field.json", "{ not json");
  write_run_report(dir.path().string());
  const std::string html = test::read_text(dir.path() / "report.html");
  EXPECT_NE(html.find("RUN failed"), std::string::npos);
  EXPECT_NE(html.find("coil supply: no answer"), std::string::npos);
  EXPECT_NE(html.find("calibration.json is missing"), std::string::npos);
  EXPECT_NE(html.find("dataset.csv is missing"), std::string::npos);
  EXPECT_NE(html.find("earth_field.json is not valid JSON"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "calibration.h"));
}

TEST(RunReport, UnexpectedShapesBecomeNotesNotFailures) {
  test::TempDir dir("run-report-shapes");
  test::write_text(dir.path() / "run.json", R"([1, 2, 3])");
  test::write_text(dir.path() / "earth_field.json",
                   R"({"checks": ["not an object"], "verification": [7]})");
  write_run_report(dir.path().string());
  const std::string html = test::read_text(dir.path() / "report.html");
  EXPECT_NE(html.find("earth_field.json has an unexpected shape"), std::string::npos);
  EXPECT_NE(html.find("NO CALIBRATION"), std::string::npos);
}

// A key renamed on the writing side must not drop the section silently: the file is a note that
// names the key, and the sections of the other files are still there.
TEST(RunReport, ARenamedKeyIsANoteNamingItNotAMissingSection) {
  test::TempDir dir("run-report-renamed");
  make_run_folder(dir.path());
  nlohmann::json e = earth_field_file();
  e["earth_field_estimate_ut"] = e["earth_field_ut"];
  e.erase("earth_field_ut");
  test::write_text(dir.path() / "earth_field.json", e.dump(2));
  write_run_report(dir.path().string());
  const std::string html = test::read_text(dir.path() / "report.html");
  EXPECT_NE(html.find("earth_field.json has an unexpected shape"), std::string::npos);
  EXPECT_NE(html.find("earth_field_ut"), std::string::npos);
  EXPECT_EQ(html.find("Coil matrix K, measured"), std::string::npos);
  EXPECT_NE(html.find("ACCEPTED"), std::string::npos);
  EXPECT_NE(html.find("T. K."), std::string::npos);
}

// The banner follows calibration::judge_run: an accepted fit with a failed field check warns.
TEST(RunReport, AFailedFieldCheckTurnsAnAcceptedFitIntoAWarning) {
  test::TempDir dir("run-report-check");
  make_run_folder(dir.path());
  runfolder::EarthFieldFile e = earth_field_file();
  e.checks.push_back({"verification", false, "largest field error 0.5 uT"});
  test::write_text(dir.path() / "earth_field.json", runfolder::file_text(e));
  write_run_report(dir.path().string());
  const std::string html = test::read_text(dir.path() / "report.html");
  EXPECT_NE(html.find("verdict warn"), std::string::npos);
  EXPECT_NE(html.find("ACCEPTED fit, but a field check failed"), std::string::npos);
  EXPECT_NE(html.find("check verification failed: largest field error 0.5 uT"), std::string::npos);
}

TEST(RunReport, CalibrateOutputFolderWithoutDatasetStillReports) {
  test::TempDir dir("run-report-calibrate");
  runfolder::write_calibration_json((dir.path() / "calibration.json").string(),
                         test::simulated_report(test::simulated_samples(60, 0.15)));
  write_run_report(dir.path().string());
  const std::string html = test::read_text(dir.path() / "report.html");
  EXPECT_NE(html.find("ACCEPTED"), std::string::npos);
  EXPECT_NE(html.find("No per-point data (dataset.csv missing)"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir.path() / "figures" / "learning.svg"));
  EXPECT_FALSE(fs::exists(dir.path() / "figures" / "error_map_after.svg"));
}

struct Image {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgb;
};

std::optional<Image> read_png(const fs::path& file) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, file.c_str())) return std::nullopt;
  image.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) return std::nullopt;
  return out;
}

// The report as a person sees it: headless Chromium renders it; the screenshot must show content
// and the verdict banner's colour in the first 800 pixel rows (a laptop screen, no scrolling).
TEST(RunReportBrowser, ChromiumRendersTheVerdictAndTheFigures) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh)";
  test::TempDir dir("run-report-browser");
  make_run_folder(dir.path());
  write_run_report(dir.path().string());
  test::TempDir profile("chromium-profile");
  const fs::path png = dir.path() / "screenshot.png";
  const auto shot = test_support::run_shell(
      "HOME=" + test::quoted(dir.path()) + " timeout 120 /usr/bin/chromium --headless --no-sandbox "
      "--disable-gpu --disable-background-networking --disable-component-update --disable-sync "
      "--disable-quic --no-first-run --user-data-dir=" + test::quoted(profile.path()) +
      " --screenshot=" + test::quoted(png) + " --window-size=1280,1600 " +
      test::quoted("file://" + (dir.path() / "report.html").string()));
  ASSERT_TRUE(fs::exists(png)) << shot.output;
  const auto image = read_png(png);
  ASSERT_TRUE(image) << "screenshot is not a readable PNG";
  EXPECT_EQ(image->width, 1280);
  ASSERT_GE(image->height, 800);
  long non_white = 0, banner = 0, blue = 0;
  for (int y = 0; y < image->height; ++y) {
    for (int x = 0; x < image->width; ++x) {
      const unsigned char* p = &image->rgb[3 * (static_cast<std::size_t>(y) * image->width + x)];
      if (p[0] < 240 || p[1] < 240 || p[2] < 240) ++non_white;
      // The accepted banner's background, #e6f4ea.
      if (y < 800 && std::abs(p[0] - 0xe6) < 6 && std::abs(p[1] - 0xf4) < 6 && std::abs(p[2] - 0xea) < 6) ++banner;
      // The figures' calibrated blue, #2166ac, somewhere on the page.
      if (std::abs(p[0] - 0x21) < 24 && std::abs(p[1] - 0x66) < 24 && std::abs(p[2] - 0xac) < 24) ++blue;
    }
  }
  const long total = static_cast<long>(image->width) * image->height;
  EXPECT_GT(non_white, total / 50) << "the screenshot is (nearly) blank";
  EXPECT_GT(banner, 20000) << "no verdict banner in the first screen";
  EXPECT_GT(blue, 200) << "no figure drawn";
  // For a person to look at: HELMCAL_KEEP_REPORT=<folder> keeps the rendered run folder.
  if (const char* keep = std::getenv("HELMCAL_KEEP_REPORT")) {
    fs::remove_all(fs::path(keep) / "chromium-profile");
    fs::copy(dir.path(), keep, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
}

}  // namespace
}  // namespace helmcal::report

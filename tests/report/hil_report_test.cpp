// `helmcal report` of a hil run (docs/hil.md): the banner, the figures drawn from hil.csv's
// applied sets and the session's figures from hil.json, from a run folder built here with known
// figures.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "report/run_report.hpp"
#include "report_test_support.hpp"
#include "runfolder/hil_file.hpp"
#include "runfolder/hil_rows_file.hpp"
#include "runfolder/run_file.hpp"

namespace hil_report_test {

using namespace helmcal;
using namespace helmcal::report;
namespace fs = std::filesystem;
using Vec3 = Eigen::Vector3d;

// 50 applied sets whose reference reads the field plus 0.02 uT on z (tracking rms 0.0200 uT), and
// one refused.
std::string hil_csv() {
  std::string out = runfolder::hil_rows_header();
  for (int i = 0; i < 50; ++i) {
    runfolder::HilRow r;
    r.client = 1;
    r.id = std::to_string(i);
    r.client_t_s = 0.04 * i;
    r.received_t_s = 1.0 + 0.04 * i;
    r.applied_t_s = r.received_t_s + 0.001;
    r.result = runfolder::HilRowsFile::kApplied;
    r.field_ut = Vec3(30 * std::cos(0.1 * i), 30 * std::sin(0.1 * i), 10);
    r.reference_ut = r.field_ut + Vec3(0, 0, 0.02);
    r.sensor_ut = 1.05 * r.field_ut;
    r.reference_t_s = r.sensor_t_s = r.applied_t_s + 0.01;
    r.held_until_t_s = r.received_t_s + 0.04;
    out += runfolder::to_csv(r);
  }
  runfolder::HilRow refused;
  refused.client = 1;
  refused.result = "out_of_reach";
  refused.applied_t_s = std::nan("");
  out += runfolder::to_csv(refused);
  return out;
}

TEST(HilReport, DrawsTheSetsLikeAPlaybackWithTheSessionsFigures) {
  test::TempDir dir("hil-report");
  test::write_text(dir.path() / "hil.csv", hil_csv());
  runfolder::HilFile f;
  f.budget_hz = 36.5;
  f.clients = 1;
  f.updates = 50;
  f.refused = 1;
  f.latency_p50_ms = 1.0;
  f.latency_p99_ms = 1.25;
  f.latency_max_ms = 2.0;
  f.rate_hz = 25.0;
  f.timeouts = {{1, 3.5, 0.625}};
  f.ended = "stopped by the operator (Ctrl-C or SIGTERM)";
  test::write_text(dir.path() / "hil.json", runfolder::file_text(f));
  runfolder::RunFile run;
  run.metadata = {"hil", "", "", ""};
  run.outcome = "done";
  test::write_text(dir.path() / "run.json", runfolder::file_text(run));
  write_run_report(dir.path().string());
  const std::string html = test::read_text(dir.path() / "report.html");
  EXPECT_NE(html.find("<h1>Hardware in the loop: hil</h1>"), std::string::npos);
  EXPECT_NE(html.find("HARDWARE IN THE LOOP done"), std::string::npos);
  EXPECT_NE(html.find("50 sets applied, 1 refused"), std::string::npos);
  EXPECT_NE(html.find("tracking rms 0.0200 µT"), std::string::npos);
  EXPECT_NE(html.find("latency p99 1.25 ms"), std::string::npos);
  EXPECT_NE(html.find("coils at zero 0.625 s after its last message"), std::string::npos);
  EXPECT_EQ(html.find("calibration.json is missing"), std::string::npos) << "a hil run makes no calibration";
  for (const char* file : {"hil_field.svg", "hil_tracking.svg", "hil_sensor.svg"}) {
    ASSERT_TRUE(fs::exists(dir.path() / "figures" / file)) << file;
    EXPECT_EQ(test::xml_problems(dir.path() / "figures" / file), "") << file;
  }
}

}  // namespace hil_report_test

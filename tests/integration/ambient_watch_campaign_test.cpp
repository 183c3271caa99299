// `ambient: watch` on the simulated lab with a known ambient step (tests/integration/
// sim-fast-ambient.yaml: 0.45 uT for 1 s of every 2 s from 3 s on): the points the campaign flags
// are exactly those taken inside a step (by the simulator's clock) or across its edge, and the
// calibration from them is not accepted: its verdict names the ambient change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "hardware/sim/ambient_disturbance.hpp"
#include "report/run_report.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/ambient_watch.hpp"
#include "tests/integration/sim_campaign.hpp"
#include "tests/integration/step_edges.hpp"
#include "tests/support/iso_time.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace ambient_watch_campaign_test {

using test::SimCampaign;

const std::string kLab = std::string(HELMCAL_SOURCE_DIR) + "/tests/integration/sim-fast-ambient.yaml";

const char* kCampaign = R"(
metadata: {name: it-ambient-watch}
ambient: {mode: watch, threshold_ut: 0.2}
steps:
  - earth_field: {current_a: 0.5, samples: 8, settle_s: 0.03}
  - sweep: {orientation: initial, points: 160, samples: 5, settle_s: 0.01}
  - calibrate: {method: scalar}
)";

TEST(AmbientWatchCampaign, TheFlaggedPointsAreThoseInsideTheStepsAndTheVerdictSaysSo) {
  const helmcal::test_support::TempDir scratch("ambient-watch");
  const std::string dir = scratch.path().string();
  const auto wall_start = std::chrono::system_clock::now();
  SimCampaign lab(kLab);
  Interrupts irq;
  const RunSummary s = lab.run(parse_procedure(kCampaign, "watch.yaml"), dir, false, irq);
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;

  const sim::AmbientStep step = lab.sim().world().config().ambient.steps.at(0);
  long flagged = 0, inside = 0, mismatched = 0, near_edge = 0;
  bool baseline_in_step = false;
  std::vector<std::pair<double, bool>> points;  // time, flagged
  long last_point = -1;
  for (const runfolder::MeasurementRow& row : runfolder::read_measurements(dir + "/measurements.csv")) {
    if (row.point == last_point) continue;
    last_point = row.point;
    ASSERT_TRUE(row.ambient_ut.has_value());
    const bool is_flagged = ambient_flagged({row.orientation, row.point, *row.ambient_ut, *row.ambient_spread_ut}, 0.2);
    points.emplace_back(std::chrono::duration<double>(test_support::parse_iso_ms(row.time) - wall_start).count(), is_flagged);
  }
  // The baseline (the earth_field step, before every point) is quiet when the points clearly outside
  // the step are quiet; the lab's step starts at 3 s, after it.
  for (const auto& [t_s, is_flagged] : points) {
    if (test::seconds_from_step_edge(step, t_s) < 0.15) {
      ++near_edge;  // a point across an edge is flagged by its movement, or not, by where it fell
      continue;
    }
    const bool on = sim::step_is_on(step, t_s);
    flagged += is_flagged;
    inside += on;
    if (on != is_flagged) ++mismatched;
    if (t_s < step.at_s - 0.15 && is_flagged) baseline_in_step = true;
  }
  ASSERT_FALSE(baseline_in_step) << "the earth_field step ran into the first step: the lab's at_s is too early";
  EXPECT_EQ(mismatched, 0) << flagged << " flagged, " << inside << " inside the steps";
  EXPECT_GE(inside, 10);
  std::cout << flagged << " points flagged, " << inside << " inside the steps, " << near_edge << " near an edge of "
            << points.size() << "\n";

  ASSERT_TRUE(s.calibration.has_value());
  EXPECT_FALSE(s.calibration->verdict.accepted);
  const auto& reasons = s.calibration->verdict.reasons;
  EXPECT_TRUE(std::any_of(reasons.begin(), reasons.end(), [](const std::string& r) {
    return r.find("the ambient field moved beyond ambient.threshold_ut 0.200 uT") != std::string::npos;
  }));

  // The report draws d over the campaign's time.
  report::write_run_report(dir);
  const std::filesystem::path figure = std::filesystem::path(dir) / "figures" / "ambient.svg";
  ASSERT_TRUE(std::filesystem::exists(figure));
  std::ifstream in(dir + "/report.html");
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_NE(html.str().find("Ambient change at the monitor"), std::string::npos);
  // The threshold the points were judged against, from run.json's ambient (the procedure's 0.2 uT).
  std::ifstream svg(figure);
  std::stringstream svg_text;
  svg_text << svg.rdbuf();
  EXPECT_NE(svg_text.str().find("ambient.threshold_ut 0.200"), std::string::npos) << "no threshold line";
  EXPECT_NE(html.str().find("ambient field moved beyond"), std::string::npos) << "the verdict's reason";
}

}  // namespace ambient_watch_campaign_test
}  // namespace helmcal::sequencer

// `ambient: {mode: watch, remeasure: 1}` on the simulated lab with a known ambient step
// (tests/integration/sim-fast-ambient.yaml: 0.45 uT for 1 s of every 2 s from 3 s on): the points
// measured again are those flagged, that is those inside a step by the simulator's clock (the
// step lasts, so the retake is flagged again), none of those outside; each point's rows are one
// attempt's; and the verdict counts the points left flagged after the retakes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <set>

#include "hardware/sim/ambient_disturbance.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/ambient_watch.hpp"
#include "tests/integration/sim_campaign.hpp"
#include "tests/integration/step_edges.hpp"
#include "tests/support/iso_time.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace ambient_remeasure_test {

using test::SimCampaign;

const std::string kLab = std::string(HELMCAL_SOURCE_DIR) + "/tests/integration/sim-fast-ambient.yaml";

const char* kCampaign = R"(
metadata: {name: it-ambient-remeasure}
ambient: {mode: watch, threshold_ut: 0.2, remeasure: 1}
steps:
  - earth_field: {current_a: 0.5, samples: 8, settle_s: 0.03}
  - sweep: {orientation: initial, points: 160, samples: 5, settle_s: 0.01}
  - calibrate: {method: scalar}
)";

// The points campaign.log says were measured again because the ambient field moved.
std::set<long> remeasured_points(const std::string& log_path) {
  std::ifstream in(log_path);
  std::set<long> out;
  std::string line;
  const std::regex re(R"(sweep initial point (\d+): the ambient field moved .* measured again \(1 of ambient\.remeasure 1\))");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, re)) out.insert(std::stol(m[1]));
  }
  return out;
}

TEST(AmbientRemeasure, ThePointsMeasuredAgainAreThoseFlaggedAndTheVerdictCountsThoseLeftFlagged) {
  const helmcal::test_support::TempDir scratch("ambient-remeasure");
  const std::string dir = scratch.path().string();
  const auto wall_start = std::chrono::system_clock::now();
  SimCampaign lab(kLab);
  Interrupts irq;
  const RunSummary s = lab.run(parse_procedure(kCampaign, "remeasure.yaml"), dir, false, irq);
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;
  const sim::AmbientStep step = lab.sim().world().config().ambient.steps.at(0);
  const std::set<long> again = remeasured_points(dir + "/campaign.log");

  std::map<long, int> rows_of;
  std::map<long, std::pair<double, bool>> point_of;  // time since the start, flagged
  for (const runfolder::MeasurementRow& row : runfolder::read_measurements(dir + "/measurements.csv")) {
    ++rows_of[row.point];
    if (point_of.count(row.point)) continue;
    ASSERT_TRUE(row.ambient_ut.has_value());
    point_of[row.point] = {std::chrono::duration<double>(test_support::parse_iso_ms(row.time) - wall_start).count(),
                           ambient_flagged({row.orientation, row.point, *row.ambient_ut, *row.ambient_spread_ut}, 0.2)};
  }
  ASSERT_EQ(point_of.size(), 160u);
  for (const auto& [point, rows] : rows_of) EXPECT_EQ(rows, 5) << "point " << point << ": more than one attempt's rows";

  long inside = 0, mismatched = 0, left_flagged = 0;
  for (const auto& [point, tf] : point_of) {
    const auto [t_s, flagged] = tf;
    left_flagged += flagged;
    if (test::seconds_from_step_edge(step, t_s) < 0.15) continue;  // either side
    const bool on = sim::step_is_on(step, t_s);
    inside += on;
    // Inside a step: flagged, measured again, flagged again (the step lasts). Outside: neither.
    if (on != (again.count(point) == 1) || on != flagged) ++mismatched;
  }
  EXPECT_GE(inside, 10);
  EXPECT_EQ(mismatched, 0) << again.size() << " measured again, " << inside << " inside the steps";
  EXPECT_GE(again.size(), static_cast<std::size_t>(inside));

  ASSERT_TRUE(s.calibration.has_value());
  EXPECT_FALSE(s.calibration->verdict.accepted);
  const std::string count = "at " + std::to_string(left_flagged) + " of 160 points";
  bool counted = false;
  for (const std::string& r : s.calibration->verdict.reasons) counted |= r.find(count) != std::string::npos;
  EXPECT_TRUE(counted) << "no reason says the ambient field moved " << count;
  std::cout << again.size() << " points measured again, " << inside << " inside the steps, " << left_flagged
            << " left flagged of 160\n";
}

}  // namespace ambient_remeasure_test
}  // namespace helmcal::sequencer

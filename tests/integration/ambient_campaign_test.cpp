// A campaign on the simulated lab with a monitor and a known ambient step (tests/integration/
// sim-fast-ambient.yaml: 0.45 uT for 1 s of every 2 s from 3 s on): the earth_field step measures
// the monitor's baseline E_m and K_m at its place, and the d(t) recorded beside every point shows
// the step at the right times and with the right size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "calibration/coil_field.hpp"
#include "hardware/sim/ambient_disturbance.hpp"
#include "runfolder/earth_field_file.hpp"
#include "runfolder/measurements_file.hpp"
#include "tests/integration/sim_campaign.hpp"
#include "tests/integration/step_edges.hpp"
#include "tests/support/iso_time.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace ambient_campaign_test {

namespace fs = std::filesystem;
using test::SimCampaign;

const std::string kLab = std::string(HELMCAL_SOURCE_DIR) + "/tests/integration/sim-fast-ambient.yaml";

const char* kCampaign = R"(
metadata: {name: it-ambient}
steps:
  - earth_field: {current_a: 0.5, samples: 8, settle_s: 0.03}
  - sweep: {orientation: initial, points: 160, samples: 5, settle_s: 0.01}
)";

TEST(AmbientCampaign, TheMonitorsBaselineIsMeasuredAndItsStepShowsInDAtTheRightTimesAndSize) {
  const helmcal::test_support::TempDir scratch("ambient");
  const std::string dir = scratch.path().string();
  // The world's time starts when the simulated lab is built, just after this.
  const auto wall_start = std::chrono::system_clock::now();
  SimCampaign lab(kLab);
  Interrupts irq;
  const RunSummary s = lab.run(parse_procedure(kCampaign, "ambient.yaml"), dir, false, irq);
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;

  // E_m and K_m at the monitor's place: K_m is the coils' matrix there, not the centre's.
  std::ifstream in(dir + "/earth_field.json");
  const runfolder::EarthFieldFile earth = nlohmann::json::parse(in).get<runfolder::EarthFieldFile>();
  ASSERT_TRUE(earth.monitor.has_value());
  const sim::World& world = lab.sim().world();
  const Mat3 k_m_true = lab.sim().monitor_config().position_m
                            ? calibration::coil_matrix_at(*world.config().geometry, world.config().coil_matrix_ut_per_a,
                                                          *lab.sim().monitor_config().position_m)
                            : Mat3::Zero();
  const Mat3 k_m = earth.monitor->coil_matrix_ut_per_a;
  // The monitor's scale (<= 0.5 %) and skew are in its K_m; the coils' departure there is far larger.
  EXPECT_LT((k_m - k_m_true).cwiseAbs().maxCoeff(), 0.5) << k_m << "\n" << k_m_true;
  EXPECT_GT((k_m - earth.coil_matrix_ut_per_a).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_GT(earth.monitor->earth_field_sigma_ut.maxCoeff(), 0.0);

  const sim::AmbientStep step = world.config().ambient.steps.at(0);
  const Vec3 u = step.ut.normalized();
  std::vector<double> on, off;
  long straddling = 0;
  long last_point = -1;
  for (const runfolder::MeasurementRow& row : runfolder::read_measurements(dir + "/measurements.csv")) {
    ASSERT_TRUE(row.ambient_ut.has_value()) << "point " << row.point;
    if (row.point == last_point) continue;  // one value per point
    last_point = row.point;
    const double t_s = std::chrono::duration<double>(test_support::parse_iso_ms(row.time) - wall_start).count();
    // Away from the step's edges by more than a point lasts and the clocks' disagreement.
    if (test::seconds_from_step_edge(step, t_s) < 0.15 || t_s < step.at_s - 0.15) {
      if (*row.ambient_spread_ut > 0.2) ++straddling;
      continue;
    }
    (sim::step_is_on(step, t_s) ? on : off).push_back(row.ambient_ut->dot(u));
    EXPECT_LT(*row.ambient_spread_ut, 0.05) << "point " << row.point << " at " << t_s << " s";
  }
  ASSERT_GE(on.size(), 10u);
  ASSERT_GE(off.size(), 10u);
  const auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  // Whether the baseline was taken in a step or not, the two groups are the step apart.
  EXPECT_NEAR(mean(on) - mean(off), step.ut.norm(), 0.03);
  for (double x : on) EXPECT_NEAR(x, mean(on), 0.03);
  for (double x : off) EXPECT_NEAR(x, mean(off), 0.03);
  std::cout << "d along the step: on " << mean(on) << " uT (" << on.size() << " points), off " << mean(off) << " uT ("
            << off.size() << "), " << straddling << " points straddling an edge\n";
}

}  // namespace ambient_campaign_test
}  // namespace helmcal::sequencer

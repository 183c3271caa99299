// `ambient: cancel` on the simulated lab with a known ambient step (tests/integration/
// sim-fast-ambient.yaml: 0.45 uT for 1 s of every 2 s from 3 s on): the field the coils made at
// the centre, by the simulator's truth (its E, its d(t), its K with the commanded currents), is
// the target within noise inside the steps as outside them, while with `ambient: off` it is the
// step away; and the cancelled movement does not reject the calibration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>

#include "hardware/sim/ambient_disturbance.hpp"
#include "runfolder/measurements_file.hpp"
#include "tests/integration/sim_campaign.hpp"
#include "tests/integration/step_edges.hpp"
#include "tests/support/iso_time.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace ambient_cancel_campaign_test {

using test::SimCampaign;

const std::string kLab = std::string(HELMCAL_SOURCE_DIR) + "/tests/integration/sim-fast-ambient.yaml";

std::string campaign(const std::string& mode) {
  return "metadata: {name: it-ambient-" + mode + "}\nambient: " + mode + R"(
steps:
  - earth_field: {current_a: 0.5, samples: 8, settle_s: 0.03}
  - sweep: {orientation: initial, points: 160, samples: 5, settle_s: 0.01}
  - calibrate: {method: scalar}
)";
}

// Per point, the simulator's true field at the centre less the target (coil frame), inside and
// outside the steps (points within 0.15 s of an edge left out: they may fall either side).
struct TruthErrors {
  std::vector<Vec3> inside, outside;
  RunSummary summary;
};

Vec3 mean(const std::vector<Vec3>& v) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

TruthErrors run_campaign(const std::string& mode) {
  const helmcal::test_support::TempDir scratch("ambient-" + mode);
  const std::string dir = scratch.path().string();
  const auto wall_start = std::chrono::system_clock::now();
  SimCampaign lab(kLab);
  Interrupts irq;
  TruthErrors out;
  out.summary = lab.run(parse_procedure(campaign(mode), mode + ".yaml"), dir, false, irq);
  if (out.summary.outcome != RunState::done) return out;
  const sim::WorldConfig& world = lab.sim().world().config();
  const sim::AmbientStep step = world.ambient.steps.at(0);
  long last_point = -1;
  for (const runfolder::MeasurementRow& row : runfolder::read_measurements(dir + "/measurements.csv")) {
    if (row.point == last_point) continue;
    last_point = row.point;
    const double t_s = std::chrono::duration<double>(test_support::parse_iso_ms(row.time) - wall_start).count();
    if (test::seconds_from_step_edge(step, t_s) < 0.15) continue;
    const Vec3 truth_ut =
        world.earth_field_ut + sim::ambient_change_ut(world.ambient, t_s) + world.coil_matrix_ut_per_a * row.set_a;
    (sim::step_is_on(step, t_s) ? out.inside : out.outside).push_back(truth_ut - row.target_coil_ut);
  }
  return out;
}

bool has_ambient_reason(const RunSummary& s) {
  if (!s.calibration) return false;
  const auto& reasons = s.calibration->verdict.reasons;
  return std::any_of(reasons.begin(), reasons.end(),
                     [](const std::string& r) { return r.find("ambient field moved") != std::string::npos; });
}

TEST(AmbientCancelCampaign, TheSensorSeesTheTargetInsideTheStepsWithCancelAndTheStepWithout) {
  const TruthErrors cancel = run_campaign("cancel");
  ASSERT_EQ(cancel.summary.outcome, RunState::done) << cancel.summary.reason;
  ASSERT_GE(cancel.inside.size(), 10u);
  ASSERT_GE(cancel.outside.size(), 10u);
  // Outside the steps the error is the cage's own (E and K as estimated); inside, with the
  // step cancelled, the same within the noise.
  const Vec3 quiet = mean(cancel.outside);
  double worst_ut = 0;
  for (const Vec3& e : cancel.inside) worst_ut = std::max(worst_ut, (e - quiet).norm());
  EXPECT_LT((mean(cancel.inside) - quiet).norm(), 0.03);  // the sensor's noise: 0.02 uT a sample
  EXPECT_LT(worst_ut, 0.05);
  ASSERT_TRUE(cancel.summary.calibration.has_value());
  EXPECT_FALSE(has_ambient_reason(cancel.summary)) << "the cancelled step rejected the calibration";

  const TruthErrors off = run_campaign("off");
  ASSERT_EQ(off.summary.outcome, RunState::done) << off.summary.reason;
  ASSERT_GE(off.inside.size(), 10u);
  const double off_ut = (mean(off.inside) - mean(off.outside)).norm();
  EXPECT_NEAR(off_ut, 0.45, 0.03);
  std::cout << "inside the steps, the true field less the target, against outside: cancel "
            << (mean(cancel.inside) - quiet).norm() << " uT (worst point " << worst_ut << " uT, " << cancel.inside.size()
            << " points), off " << off_ut << " uT\n";
}

}  // namespace ambient_cancel_campaign_test
}  // namespace helmcal::sequencer

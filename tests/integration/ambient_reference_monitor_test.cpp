// The reference as the monitor (`monitor: {use: reference}`) on the drifting simulated lab
// (config/simulated-drifting-reference-monitor.yaml, its lift's 0.45 uT step made to come for 1 s
// of every 2 s from 12 s on, once the longer earth_field is done): the earth_field step estimates E
// and K at the centre, the simulated operator moves the reference to the monitor's place, and the
// reversals there give E_m and K_m (the coils' matrix at that place, by the simulator's truth).
// Then, as for a separate monitor: under `watch` the flagged points are exactly those inside the
// steps by the simulator's clock and the verdict names the ambient change; under `cancel` the
// field the coils made at the centre (the simulator's E, d(t) and K with the commanded currents)
// is the target inside the steps as outside them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "calibration/coil_field.hpp"
#include "hardware/sim/ambient_disturbance.hpp"
#include "runfolder/earth_field_file.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/ambient_watch.hpp"
#include "tests/integration/sim_campaign.hpp"
#include "tests/integration/step_edges.hpp"
#include "tests/support/iso_time.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace ambient_reference_monitor_test {

using test::SimCampaign;

// The shipped lab with its step faster and later, written into `dir`.
std::string reference_monitor_lab(const std::string& dir) {
  const std::string source = std::string(HELMCAL_SOURCE_DIR) + "/config/";
  YAML::Node doc = YAML::LoadFile(source + "simulated-drifting-reference-monitor.yaml");
  doc["supply"]["register_map"] = source + doc["supply"]["register_map"].as<std::string>();
  YAML::Node step = doc["simulation"]["ambient"]["steps"][0];
  // The estimate reads the reference (20 Hz, 8 samples) 16 times, about 8 s: the first step after it.
  step["at_s"] = 12.0;
  step["for_s"] = 1.0;
  step["every_s"] = 2.0;
  YAML::Emitter out;
  out << doc;
  const std::string path = dir + "/reference-monitor-fast.yaml";
  std::ofstream(path) << out.c_str() << "\n";
  return path;
}

std::string campaign(const std::string& ambient) {
  return "metadata: {name: it-reference-monitor}\nambient: " + ambient + R"(
steps:
  - earth_field: {current_a: 0.5, samples: 8, settle_s: 0.03}
  - sweep: {orientation: initial, points: 100, samples: 3, settle_s: 0.01}
  - calibrate: {method: scalar}
)";
}

// A measured point, by the simulator's clock; those within 0.15 s of an edge are left out.
struct Point {
  double t_s = 0;
  bool inside = false;
  runfolder::MeasurementRow row;
};

struct Campaign {
  RunSummary summary;
  runfolder::EarthFieldFile earth;
  std::vector<Point> points;
  long near_edge = 0;
  Mat3 k_m_true = Mat3::Zero();
  Vec3 reference_at_end_m = Vec3::Zero();
  double earth_field_done_s = 0;
  sim::WorldConfig world;
};

Campaign run_campaign(const std::string& ambient, const std::string& name) {
  const helmcal::test_support::TempDir scratch("reference-monitor-" + name);
  const std::string dir = scratch.path().string();
  const std::string config = reference_monitor_lab(dir);
  std::filesystem::create_directories(dir + "/run");
  // The world's time starts when the simulated lab is built, just after this.
  const auto wall_start = std::chrono::system_clock::now();
  SimCampaign lab(config);
  Interrupts irq;
  Campaign out;
  out.summary = lab.run(parse_procedure(campaign(ambient), name + ".yaml"), dir + "/run", false, irq);
  if (out.summary.outcome != RunState::done) return out;
  out.world = lab.sim().world().config();
  out.reference_at_end_m = lab.sim().world().reference_position_m();
  out.k_m_true = calibration::coil_matrix_at(*out.world.geometry, out.world.coil_matrix_ut_per_a,
                                             lab.config().monitor->position_m);
  std::ifstream in(dir + "/run/earth_field.json");
  out.earth = nlohmann::json::parse(in).get<runfolder::EarthFieldFile>();
  out.earth_field_done_s =
      std::chrono::duration<double>(test_support::parse_iso_ms(out.earth.time) - wall_start).count();
  const sim::AmbientStep step = out.world.ambient.steps.at(0);
  long last_point = -1;
  for (const runfolder::MeasurementRow& row : runfolder::read_measurements(dir + "/run/measurements.csv")) {
    if (row.point == last_point) continue;
    last_point = row.point;
    const double t_s = std::chrono::duration<double>(test_support::parse_iso_ms(row.time) - wall_start).count();
    if (test::seconds_from_step_edge(step, t_s) < 0.15) {
      ++out.near_edge;
      continue;
    }
    out.points.push_back({t_s, sim::step_is_on(step, t_s), row});
  }
  return out;
}

bool has_ambient_reason(const RunSummary& s) {
  if (!s.calibration) return false;
  const auto& reasons = s.calibration->verdict.reasons;
  return std::any_of(reasons.begin(), reasons.end(),
                     [](const std::string& r) { return r.find("ambient field moved") != std::string::npos; });
}

// What both campaigns must show of the move: the reference ends at the monitor's place, its
// baseline was measured there (K_m the coils' matrix at that place, not the centre's), and the
// estimate was over before the first step came.
void expect_the_move(const Campaign& c) {
  ASSERT_TRUE(c.earth.monitor.has_value());
  EXPECT_TRUE(c.earth.monitor->is_reference);
  EXPECT_TRUE(c.reference_at_end_m.isApprox(c.earth.monitor->position_m)) << c.reference_at_end_m.transpose();
  EXPECT_GT(c.reference_at_end_m.norm(), 0.2);
  EXPECT_EQ(c.earth.monitor->reversals.size(), 6u);
  const Mat3& k_m = c.earth.monitor->coil_matrix_ut_per_a;
  EXPECT_LT((k_m - c.k_m_true).cwiseAbs().maxCoeff(), 0.5) << k_m << "\n" << c.k_m_true;
  EXPECT_GT((k_m - c.earth.coil_matrix_ut_per_a).cwiseAbs().maxCoeff(), 1.0);
  // E and K were measured at the centre: the centre's K, within the reference's noise.
  EXPECT_LT((c.earth.coil_matrix_ut_per_a - c.world.coil_matrix_ut_per_a).cwiseAbs().maxCoeff(), 0.5);
  ASSERT_LT(c.earth_field_done_s, c.world.ambient.steps.at(0).at_s - 0.15)
      << "the earth_field step ran into the first step: the test lab's at_s is too early";
}

TEST(AmbientReferenceMonitor, WatchFlagsThePointsInsideTheStepsWithTheReferenceAtItsPlace) {
  const Campaign c = run_campaign("{mode: watch, threshold_ut: 0.2}", "watch");
  ASSERT_EQ(c.summary.outcome, RunState::done) << c.summary.reason;
  expect_the_move(c);
  long flagged = 0, inside = 0, mismatched = 0;
  for (const Point& p : c.points) {
    ASSERT_TRUE(p.row.ambient_ut.has_value()) << "point " << p.row.point;
    const bool is_flagged =
        ambient_flagged({p.row.orientation, p.row.point, *p.row.ambient_ut, *p.row.ambient_spread_ut}, 0.2);
    flagged += is_flagged;
    inside += p.inside;
    if (p.inside != is_flagged) ++mismatched;
  }
  EXPECT_EQ(mismatched, 0) << flagged << " flagged, " << inside << " inside the steps";
  EXPECT_GE(inside, 10);
  EXPECT_GE(static_cast<long>(c.points.size()) - inside, 10);
  std::cout << "reference as the monitor, watch: " << flagged << " points flagged, " << inside << " inside the steps, "
            << c.near_edge << " near an edge of " << c.points.size() + c.near_edge << "\n";
  ASSERT_TRUE(c.summary.calibration.has_value());
  EXPECT_FALSE(c.summary.calibration->verdict.accepted);
  EXPECT_TRUE(has_ambient_reason(c.summary));
}

TEST(AmbientReferenceMonitor, CancelMakesTheTargetAtTheCentreInsideTheStepsAsOutside) {
  const Campaign c = run_campaign("cancel", "cancel");
  ASSERT_EQ(c.summary.outcome, RunState::done) << c.summary.reason;
  expect_the_move(c);
  // Per point, the simulator's true field at the centre less the target (coil frame).
  std::vector<Vec3> inside, outside;
  for (const Point& p : c.points) {
    const Vec3 truth_ut = c.world.earth_field_ut + sim::ambient_change_ut(c.world.ambient, p.t_s) +
                          c.world.coil_matrix_ut_per_a * p.row.set_a;
    (p.inside ? inside : outside).push_back(truth_ut - p.row.target_coil_ut);
  }
  ASSERT_GE(inside.size(), 10u);
  ASSERT_GE(outside.size(), 10u);
  const auto mean = [](const std::vector<Vec3>& v) {
    Vec3 sum = Vec3::Zero();
    for (const Vec3& x : v) sum += x;
    return Vec3(sum / static_cast<double>(v.size()));
  };
  const Vec3 quiet = mean(outside);
  // How far each point is from the quiet mean: its worst and its rms, inside and outside.
  const auto spread = [&](const std::vector<Vec3>& v) {
    double worst = 0, sum2 = 0;
    for (const Vec3& e : v) {
      worst = std::max(worst, (e - quiet).norm());
      sum2 += (e - quiet).squaredNorm();
    }
    return std::pair<double, double>{worst, std::sqrt(sum2 / static_cast<double>(v.size()))};
  };
  const auto [worst_ut, rms_in_ut] = spread(inside);
  const auto [worst_out_ut, rms_out_ut] = spread(outside);
  // Inside the steps as outside: the step is cancelled to within 0.03 uT on the mean, as with a
  // separate monitor. Each point, inside as outside, carries the noise of the one or two reference
  // samples its d came from (10 nT per axis, ten times the simulated fluxgate's) and the errors of
  // K and K_m (8 such samples a reversal) times its currents: about 0.02 uT per axis, and the
  // outside points were up to 0.056 uT from their mean when this was written. So each inside
  // point within 0.1 uT: far below the 0.45 uT an uncancelled step leaves.
  EXPECT_LT((mean(inside) - quiet).norm(), 0.03);
  EXPECT_LT(worst_ut, 0.1);
  EXPECT_FALSE(has_ambient_reason(c.summary)) << "the cancelled step rejected the calibration";
  std::cout << "reference as the monitor, cancel: inside the steps, the true field less the target moved "
            << (mean(inside) - quiet).norm() << " uT from outside; per point inside rms " << rms_in_ut << " uT (worst "
            << worst_ut << ", " << inside.size() << " points), outside rms " << rms_out_ut << " uT (worst "
            << worst_out_ut << ", " << outside.size() << ")\n";
}

}  // namespace ambient_reference_monitor_test
}  // namespace helmcal::sequencer

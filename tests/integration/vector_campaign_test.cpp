// The four-orientation campaign with `calibrate: {method: all}` on a simulated lab whose sensor is
// mounted rotated (simulation.sensor.mounting_rotation_deg): the vector fit must find the
// simulator's rotation within its sigma and the residual field e, and the report must show the
// methods compared with both method figures.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>

#include "calibration/rotation.hpp"
#include "report/run_report.hpp"
#include "tests/integration/sim_campaign.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace {

namespace fs = std::filesystem;
using test::SimCampaign;

constexpr double kDeg = 180.0 / std::numbers::pi;

// Four orientations (the turn about x cancels e in the average), 40 points x 2 samples each, so
// the whole campaign takes seconds.
const char* kVectorCampaign = R"(
metadata: {name: it-vector}
steps:
  - check
  - earth_field: {current_a: 0.5, samples: 8, settle_s: 0.03, max_error_ut: 0.3}
  - prompt: {message: mount, orientation: initial}
  - sweep: {orientation: initial, points: 40, samples: 2, settle_s: 0.01}
  - prompt: {message: turn z, orientation: z180}
  - sweep: {orientation: z180, flip: [x, y], points: 40, samples: 2, settle_s: 0.01}
  - prompt: {message: turn y, orientation: y180}
  - sweep: {orientation: y180, flip: [x, z], points: 40, samples: 2, settle_s: 0.01}
  - prompt: {message: turn x, orientation: x180}
  - sweep: {orientation: x180, flip: [y, z], points: 40, samples: 2, settle_s: 0.01}
  - combine: {use: four_orientation_average, joint_fit: true}
  - calibrate: {method: all}
)";

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void replace_once(std::string& text, const std::string& what, const std::string& with) {
  const auto at = text.find(what);
  ASSERT_NE(at, std::string::npos) << what;
  text.replace(at, what.size(), with);
}

// sim-fast.yaml with the sensor mounted [1.0, -0.7, 1.2] deg (R = Rz Ry Rx, sensor -> fixture,
// docs/simulation.md) and the datasheet's 0.15 uT of noise (sim-fast's 0.02 uT would make the
// rotation's sigma smaller than what the estimated coil matrix leaves), written beside the run.
std::string mounted_config(const fs::path& dir) {
  std::string text = read_text(fs::path(HELMCAL_SOURCE_DIR) / "tests/integration/sim-fast.yaml");
  replace_once(text, "../../config/presets/", std::string(HELMCAL_SOURCE_DIR) + "/config/presets/");
  replace_once(text, "    truth_field_ut: 60\n    noise_ut: 0.02\n",
               "    truth_field_ut: 60\n    mounting_rotation_deg: [1.0, -0.7, 1.2]\n    noise_ut: 0.15\n");
  const fs::path file = dir / "sim-mounted.yaml";
  std::ofstream(file) << text;
  return file.string();
}

TEST(VectorCampaign, MethodAllFindsTheSimulatorsMountingWithinItsSigmaAndReportsEveryMethod) {
  const helmcal::test_support::TempDir dir_scratch("vector");
  const std::string dir = dir_scratch.path().string();
  const helmcal::test_support::TempDir config_scratch("vector-config");
  const fs::path config_dir = config_scratch.path();
  SimCampaign lab(mounted_config(config_dir));
  Interrupts irq;
  const RunSummary s = lab.run(parse_procedure(kVectorCampaign, "vector.yaml"), dir, false, irq);
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;
  ASSERT_TRUE(s.calibration && s.calibration->vector && s.calibration->ellipsoid);
  const auto& v = *s.calibration->vector;
  EXPECT_TRUE(v.verdict.accepted) << (v.verdict.reasons.empty() ? "" : v.verdict.reasons[0]);

  const Eigen::Matrix3d truth = calibration::rotation_exp(Vec3(0, 0, 1.2 / kDeg)) *
                                calibration::rotation_exp(Vec3(0, -0.7 / kDeg, 0)) *
                                calibration::rotation_exp(Vec3(1.0 / kDeg, 0, 0));
  const Vec3 error_deg = calibration::rotation_log(v.rotation * truth.transpose()) * kDeg;
  std::cout << "rotation error " << error_deg.transpose() << " deg, sigma "
            << v.rotation_sigma_deg.transpose() << " deg\n";
  for (int a = 0; a < 3; ++a) {
    EXPECT_GT(v.rotation_sigma_deg(a), 0.0);
    EXPECT_LT(std::abs(error_deg(a)), 4.0 * v.rotation_sigma_deg(a))
        << "axis " << a << ": " << error_deg.transpose() << " deg, sigma " << v.rotation_sigma_deg.transpose();
  }
  // e = E - E_hat: the reference's offset, negated (sim-fast.yaml: [2.4, -1.8, 1.2] uT).
  ASSERT_TRUE(v.residual_field_ut && v.residual_field_sigma_ut);
  EXPECT_LT((*v.residual_field_ut - Vec3(-2.4, 1.8, -1.2)).cwiseAbs().maxCoeff(), 0.1)
      << v.residual_field_ut->transpose();
  // The scalar fit cannot see the rotation; the vector fit takes it out of the heading.
  ASSERT_TRUE(s.calibration->heading_after);
  EXPECT_GT(s.calibration->heading_after->rms_deg, 4.0 * v.metrics.heading_rms_deg);

  // What `helmcal run` does after the engine: the report of the run folder.
  report::write_run_report(dir);
  for (const char* f : {"figures/heading_methods.svg", "figures/vector_residual_map.svg"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  const std::string html = read_text(fs::path(dir) / "report.html");
  EXPECT_NE(html.find("<td>ellipsoid</td>"), std::string::npos) << "the methods table's three rows";
  EXPECT_NE(html.find("<td>vector</td>"), std::string::npos);
}

}  // namespace
}  // namespace helmcal::sequencer

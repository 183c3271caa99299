// The shipped simulated lab with two sensors (config/simulated-two-sensors.yaml: an HMC5883L
// mounted 1.0 deg about x at the centre, an RM3100 line sensor mounted -2.5 deg about y on a boom)
// through a three-orientation campaign with every method: each sensor gets its own fit, and their
// relative rotation R_ab = R_a^T R_b is the simulator's within 0.05 deg and a few of its sigma.
// The report writes each sensor's prefixed header and alignment.h.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>

#include "calibration/rotation.hpp"
#include "report/run_report.hpp"
#include "runfolder/alignment_file.hpp"
#include "tests/integration/sim_campaign.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::sequencer {
namespace two_sensor_campaign_test {

namespace fs = std::filesystem;
using test::SimCampaign;

constexpr double kDeg = 180.0 / std::numbers::pi;

const char* kCampaign = R"(
metadata: {name: it-two-sensors}
sensors: {adcs: {}, boom: {}}
steps:
  - check
  - earth_field: {current_a: 0.5, samples: 8, settle_s: 0.03}
  - prompt: {message: mount, orientation: initial}
  - self_test
  - sweep: {orientation: initial, points: 100, samples: 2, settle_s: 0.01}
  - prompt: {message: turn z, orientation: z180}
  - sweep: {orientation: z180, flip: [x, y], points: 100, samples: 2, settle_s: 0.01}
  - prompt: {message: turn y, orientation: y180}
  - sweep: {orientation: y180, flip: [x, z], points: 100, samples: 2, settle_s: 0.01}
  - combine: {use: three_orientation_average, joint_fit: true}
  - calibrate: {method: all}
)";

// The simulator's mounting of a sensor (sensor -> fixture = Rz Ry Rx), as the config gives it.
Eigen::Matrix3d mounting(const YAML::Node& config, const char* sensor) {
  const YAML::Node deg = config["simulation"]["sensors"][sensor]["mounting_rotation_deg"];
  return calibration::rotation_exp(Vec3(0, 0, deg[2].as<double>() / kDeg)) *
         calibration::rotation_exp(Vec3(0, deg[1].as<double>() / kDeg, 0)) *
         calibration::rotation_exp(Vec3(deg[0].as<double>() / kDeg, 0, 0));
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(TwoSensorCampaign, EachSensorGetsItsFitAndTheirRelativeRotationIsTheSimulators) {
  const std::string config = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-two-sensors.yaml";
  const helmcal::test_support::TempDir scratch("two-sensors");
  const std::string dir = scratch.path().string();
  SimCampaign lab(config);
  Interrupts irq;
  const RunSummary s = lab.run(parse_procedure(kCampaign, "two.yaml"), dir, false, irq);
  ASSERT_EQ(s.outcome, RunState::done) << s.reason;

  const runfolder::AlignmentFile a = runfolder::read_alignment_file(dir + "/alignment.json");
  ASSERT_EQ(a.pairs.size(), 1u);
  const runfolder::AlignmentPairRecord& p = a.pairs[0];
  EXPECT_EQ(p.sensor_a, "adcs");
  EXPECT_EQ(p.sensor_b, "boom");
  const YAML::Node doc = YAML::LoadFile(config);
  const Eigen::Matrix3d truth = mounting(doc, "adcs").transpose() * mounting(doc, "boom");
  ASSERT_GT(calibration::rotation_log(truth).norm() * kDeg, 2.0) << "the config's mountings changed";
  const Vec3 error_deg = calibration::rotation_log(truth.transpose() * p.rotation) * kDeg;
  std::cout << "R_adcs_boom " << p.angle_deg << " deg, error " << error_deg.transpose() << " deg, sigma "
            << p.sigma_deg.transpose() << " deg, residual rms " << p.residual_rms_ut << " uT\n";
  EXPECT_LT(error_deg.norm(), 0.05) << error_deg.transpose();
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(p.sigma_deg(k), 0.0);
    EXPECT_LT(std::abs(error_deg(k)), 4.0 * p.sigma_deg(k) + 0.005) << "axis " << k;
  }
  EXPECT_EQ(p.residual_ut.size(), 300u) << "every point both sensors measured";

  // What `helmcal run` does after the engine: the report of the run folder and the headers.
  report::write_run_report(dir);
  for (const char* f : {"alignment.h", "sensors/adcs/calibration.h", "sensors/boom/calibration.h", "calibration.h"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  EXPECT_NE(read_text(fs::path(dir) / "sensors/boom/calibration.h").find("helmcal_boom_"), std::string::npos);
  const std::string html = read_text(fs::path(dir) / "report.html");
  EXPECT_NE(html.find("Relative alignment of the sensors"), std::string::npos);
  EXPECT_NE(html.find("<td>boom</td>"), std::string::npos) << "the sensors table";
}

}  // namespace two_sensor_campaign_test
}  // namespace helmcal::sequencer

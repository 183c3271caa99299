// `helmcal run` on the shipped simulated lab with two sensors: each sensor's files, sensors.json
// with the coils' field departure at the boom's place (Biot-Savart of the config's geometry), the
// report's tables and headers; and a procedure naming a sensor the lab lacks refused before
// anything opens.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "calibration/coil_field.hpp"
#include "hardware/lab_config.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/text_file.hpp"

namespace two_sensor_run_test {

namespace fs = std::filesystem;
using helmcal::test_support::run_shell;

const char* kShortCampaign = R"(
metadata: {name: cli-two-sensors}
sensors: {adcs: {}, boom: {}}
steps:
  - check
  - earth_field: {current_a: 0.5, samples: 4, settle_s: 0.03}
  - prompt: {message: mount, orientation: initial}
  - sweep: {orientation: initial, points: 20, samples: 2, settle_s: 0.01}
  - prompt: {message: turn z, orientation: z180}
  - sweep: {orientation: z180, flip: [x, y], points: 20, samples: 2, settle_s: 0.01}
  - calibrate
)";

TEST(TwoSensorRunCli, EachSensorHasItsFilesAndTheBoomItsCoilFieldDeparture) {
  const helmcal::test_support::TempDir scratch("cli-two-sensors");
  const fs::path procedure = scratch.path() / "two.yaml";
  std::ofstream(procedure) << kShortCampaign;
  const std::string config = std::string(HELMCAL_SOURCE_DIR) + "/config/simulated-two-sensors.yaml";
  const fs::path run_dir = scratch.path() / "run";
  const auto r = run_shell(std::string(HELMCAL_BINARY) + " run " + procedure.string() + " --config " + config +
                           " --yes --out " + run_dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"sensors/adcs/calibration.json", "sensors/boom/calibration.json", "sensors/adcs/calibration.h",
                        "sensors/boom/calibration.h", "calibration.json", "calibration.h", "sensors.json"}) {
    EXPECT_TRUE(fs::exists(run_dir / f)) << f;
  }
  std::ifstream in(run_dir / "sensors.json");
  const nlohmann::json sensors = nlohmann::json::parse(in);
  ASSERT_EQ(sensors["sensors"].size(), 2u);
  const nlohmann::json& boom = sensors["sensors"][1];
  ASSERT_EQ(boom["name"], "boom");
  // The worst of the two orientations: the boom's place turned by each.
  const helmcal::hardware::LabConfig lab = helmcal::hardware::load_lab_config(config);
  ASSERT_TRUE(lab.coils.geometry.has_value());
  const helmcal::hardware::Vec3 p = *lab.find_sensor("boom")->position_m;
  const double expected_ppm =
      std::max(helmcal::calibration::field_departure_ppm(*lab.coils.geometry, p),
               helmcal::calibration::field_departure_ppm(*lab.coils.geometry,
                                                         helmcal::hardware::rotation(helmcal::hardware::Orientation::z180) * p));
  ASSERT_GT(expected_ppm, 100.0) << "the boom sits where the coils' field departs";
  EXPECT_NEAR(boom["coil_field_departure"].get<double>() * 1e6, expected_ppm, 1e-6);
  EXPECT_NEAR(boom["coil_field_error_ut"].get<double>(), expected_ppm * 1e-6 * 60.0, 1e-9);
  EXPECT_EQ(sensors["sensors"][0]["coil_field_departure"].get<double>(), 0.0) << "adcs sits at the centre";
  const std::string html = helmcal::test_support::read_text(run_dir / "report.html");
  EXPECT_NE(html.find("<h2>Sensors</h2>"), std::string::npos);
  EXPECT_NE(html.find(" ppm = "), std::string::npos);
}

TEST(TwoSensorRunCli, ASensorTheLabLacksIsRefusedBeforeAnythingOpens) {
  const helmcal::test_support::TempDir scratch("cli-two-sensors-bad");
  const fs::path procedure = scratch.path() / "bad.yaml";
  std::ofstream(procedure) << "metadata: {name: bad}\nsensors: [adcs, mast]\nsteps:\n  - check\n";
  const fs::path run_dir = scratch.path() / "run";
  const auto r = run_shell(std::string(HELMCAL_BINARY) + " run " + procedure.string() + " --config " +
                           HELMCAL_SOURCE_DIR + "/config/simulated-two-sensors.yaml --yes --out " + run_dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2:17: sensor 'mast' is not a sensor of the lab"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("has: adcs, boom"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(run_dir));
}

}  // namespace two_sensor_run_test

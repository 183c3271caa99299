// A campaign of two sensors against the in-test fake lab: sensors.json and each sensor's own
// files read back through their types, and the report shows both.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "report/html_report.hpp"
#include "report/run_view.hpp"
#include "runfolder/sensors_file.hpp"
#include "sequencer/fake_campaign.hpp"

namespace helmcal::runfolder {
namespace two_sensor_run_test {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(TwoSensorRun, SensorsJsonAndEachSensorsFilesReadBackAndTheReportShowsBoth) {
  helmcal::test::FakeCampaign campaign("two-sensor-files");
  helmcal::test::FakeMagnetometer boom{campaign.world, true, Vec3::Zero(), 0.05};
  campaign.second_sensor = &boom;
  ASSERT_EQ(campaign.run().outcome, sequencer::RunState::done);

  std::ifstream in(fs::path(campaign.dir) / SensorsFile::kFileName);
  const SensorsFile sensors = json::parse(in).get<SensorsFile>();
  ASSERT_EQ(sensors.sensors.size(), 2u);
  EXPECT_EQ(sensors.sensors[0].name, "adcs");
  EXPECT_EQ(sensors.sensors[1].name, "boom");
  EXPECT_EQ(sensors.sensors[1].device, "fake HMC5883L");
  EXPECT_TRUE(sensors.sensors[1].left_out.empty());
  EXPECT_EQ(json(sensors)["schema_version"], kSchemaVersion);

  const report::RunView view = report::load_run_view(campaign.dir);
  EXPECT_TRUE(view.notes.empty()) << view.notes.front();
  ASSERT_EQ(view.sensors.size(), 2u);
  for (const report::SensorView& s : view.sensors) {
    ASSERT_TRUE(s.calibration.has_value()) << s.entry.name;
    EXPECT_TRUE(s.calibration->verdict.accepted) << s.entry.name;
    ASSERT_TRUE(s.self_test.has_value()) << s.entry.name;
    EXPECT_TRUE(s.self_test->passed) << s.entry.name;
  }
  EXPECT_NE(view.sensors[0].calibration->after.std_ut, view.sensors[1].calibration->after.std_ut)
      << "each sensor's own fit, not the primary's twice";
  const std::string html = report::render_report(view).html;
  EXPECT_NE(html.find("<h2>Sensors</h2>"), std::string::npos);
  EXPECT_NE(html.find("<td>adcs</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>boom</td>"), std::string::npos);
}

TEST(TwoSensorRun, TheBannerIsNotAcceptedWhenAnotherSensorsFitIsRejected) {
  helmcal::test::FakeCampaign campaign("two-sensor-verdict");
  helmcal::test::FakeMagnetometer boom{campaign.world, true, Vec3::Zero(), 0.05};
  campaign.second_sensor = &boom;
  ASSERT_EQ(campaign.run().outcome, sequencer::RunState::done);
  const auto banner = [&] {
    const std::string html = report::render_report(report::load_run_view(campaign.dir)).html;
    return html.substr(html.find("id=\"verdict\""), html.find("</section>") - html.find("id=\"verdict\""));
  };
  EXPECT_EQ(banner().find("REJECTED"), std::string::npos) << banner();
  EXPECT_NE(banner().find("sensor boom: std after"), std::string::npos) << banner();
  // boom's fit rejected, as a fit beyond its noise floor would be: the run is not accepted.
  const fs::path boom_file = fs::path(campaign.dir) / "sensors/boom/calibration.json";
  std::ifstream in(boom_file);
  json j = json::parse(in);
  in.close();
  j["accepted"] = false;
  j["reasons"] = json::array({"after std 3.1 x the noise floor"});
  std::ofstream(boom_file) << j.dump();
  EXPECT_NE(banner().find("sensor boom: after std 3.1 x the noise floor"), std::string::npos) << banner();
  EXPECT_NE(banner().find("REJECTED"), std::string::npos) << banner();
}

TEST(TwoSensorRun, AOneSensorRunWritesNoSensorsJsonAndNoSensorsFolder) {
  helmcal::test::FakeCampaign campaign("one-sensor-files");
  ASSERT_EQ(campaign.run().outcome, sequencer::RunState::done);
  EXPECT_FALSE(fs::exists(fs::path(campaign.dir) / SensorsFile::kFileName));
  EXPECT_FALSE(fs::exists(fs::path(campaign.dir) / "sensors"));
}

}  // namespace two_sensor_run_test
}  // namespace helmcal::runfolder

// The procedure check on a lab whose monitor is the reference (`monitor: {use: reference}`): the
// first earth_field step leaves the reference at the monitor's place, so a later step that reads
// it as the field at the centre (another earth_field, a playback) is refused at its place, saying
// what to do; the steps that do not (check, prompt, sweeps, calibrate) pass.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "sequencer/procedure.hpp"

namespace helmcal::sequencer {
namespace reference_monitor_check_test {

LabLimits reference_monitor_lab() {
  LabLimits l;
  l.matrix_ut_per_a = Mat3::Identity() * 40.0;
  l.max_current_a = 3.0;
  l.earth_field_max_ut = 55.0;
  l.config_path = "config/simulated-drifting-reference-monitor.yaml";
  l.has_monitor = true;
  l.monitor_is_reference = true;
  return l;
}

std::string refusal_of(const std::string& text, const LabLimits& limits) {
  try {
    check_physics(parse_procedure(text, "p.yaml"), limits);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ReferenceMonitorCheck, ASecondEarthFieldAfterTheMoveIsRefusedAtItsPlace) {
  const std::string text = R"(metadata: {name: twice}
ambient: cancel
steps:
  - earth_field
  - sweep: {orientation: initial, points: 10}
  - earth_field
)";
  const std::string e = refusal_of(text, reference_monitor_lab());
  EXPECT_EQ(e.rfind("p.yaml:6:5: a second earth_field", 0), 0u) << e;
  EXPECT_NE(e.find("monitor: use: reference in config/simulated-drifting-reference-monitor.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("the earth_field step at p.yaml:4:5 leaves at its monitoring place"), std::string::npos) << e;
  EXPECT_NE(e.find("give the lab a separate monitor magnetometer"), std::string::npos) << e;
  // A separate monitor stays at its own place: the same procedure passes.
  LabLimits separate = reference_monitor_lab();
  separate.monitor_is_reference = false;
  EXPECT_EQ(refusal_of(text, separate), "no error");
}

TEST(ReferenceMonitorCheck, APlaybackAfterTheMoveIsRefusedSayingToPlayItApart) {
  const std::string text = R"(metadata: {name: play-after}
steps:
  - earth_field
  - playback: {profile: orbit.csv}
)";
  const std::string e = refusal_of(text, reference_monitor_lab());
  EXPECT_EQ(e.rfind("p.yaml:4:5: playback after the earth_field step at p.yaml:3:5", 0), 0u) << e;
  EXPECT_NE(e.find("reads the reference as the field at the coil centre"), std::string::npos) << e;
  EXPECT_NE(e.find("`helmcal play`"), std::string::npos) << e;
}

TEST(ReferenceMonitorCheck, StepsThatDoNotReadTheReferenceAsTheCentrePassAfterTheMove) {
  const std::string text = R"(metadata: {name: campaign}
ambient: watch
steps:
  - check
  - earth_field
  - sweep: {orientation: initial, points: 10}
  - check
  - prompt: {message: turn it, orientation: x180}
  - sweep: {orientation: x180, points: 10}
  - wait: {duration_s: 1}
  - calibrate: {method: scalar}
)";
  EXPECT_EQ(refusal_of(text, reference_monitor_lab()), "no error");
}

}  // namespace reference_monitor_check_test
}  // namespace helmcal::sequencer

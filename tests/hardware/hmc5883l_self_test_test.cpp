// The driver's self-test against the simulated chip (Hmc5883lChip behind the pty bridge): the chip
// itself reports bias minus external field, so the ambient field and the axis mapping must not
// matter, and a dead axis or a saturated reading must be named.
#include <cmath>

#include "hardware/hardware_error.hpp"
#include "sim_serial_fixture.hpp"

namespace {

using namespace helmcal;
using namespace std::chrono_literals;
using namespace helmcal::hardware;
using helmcal::test::SimSensorFixture;

// A 50 uT ambient field, mostly on one axis, so that subtracting it twice would show.
sim::WorldConfig ambient_50ut() {
  sim::WorldConfig w;
  w.earth_field_ut = Vec3(30.0, 0.0, -40.0);
  return w;
}

struct SelfTest : SimSensorFixture {
  SelfTest() : SimSensorFixture(ambient_50ut()) {}
  static sim::SimSensorConfig noisy_config() {
    auto c = quiet_config();
    c.noise_ut = 0.15;  // the paper's noise floor, so the limits are met with noise too
    return c;
  }
  SelfTestResult run_self_test(const SensorConfig& c) {
    Hmc5883lBridge bridge(c);
    bridge.open();
    SelfTestResult r = bridge.self_test();
    bridge.close();
    return r;
  }
};

TEST_F(SelfTest, PassesInEveryFixtureOrientationWith50uTAmbient) {
  start(noisy_config());
  for (const Orientation o : {Orientation::initial, Orientation::z180, Orientation::y180, Orientation::x180}) {
    world.set_orientation(o);
    ASSERT_NEAR(world.field_in_sensor_frame_ut().norm(), 50.0, 1e-9);
    const SelfTestResult r = run_self_test(driver_config());
    EXPECT_TRUE(r.passed) << to_string(o) << ": " << r.detail;
    // 1.16 Ga and 1.08 Ga at 390 LSb/Ga (datasheet p.19), whatever the ambient field.
    EXPECT_NEAR(r.positive_bias_counts.x(), 452, 3) << to_string(o);
    EXPECT_NEAR(r.positive_bias_counts.y(), 452, 3) << to_string(o);
    EXPECT_NEAR(r.positive_bias_counts.z(), 421, 3) << to_string(o);
    EXPECT_NEAR(r.negative_bias_counts.z(), -421, 3) << to_string(o);
    EXPECT_NE(r.detail.find("gain 390"), std::string::npos) << r.detail;
  }
}

TEST_F(SelfTest, PassesForEveryAxisOrderAndSignsAndReportsTheSign) {
  start(quiet_config());
  const std::array<std::array<int, 3>, 6> orders{{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  const std::array<std::array<int, 3>, 2> signs{{{-1, 1, -1}, {1, -1, -1}}};
  for (const auto& order : orders) {
    for (const auto& sign : signs) {
      device.reset();
      auto sc = quiet_config();
      sc.emit_order = order;
      sc.emit_sign = sign;
      start(sc);
      SensorConfig c = driver_config();
      c.axes.order = order;
      c.axes.sign = sign;  // configured to undo what the bridge does
      const SelfTestResult r = run_self_test(c);
      EXPECT_TRUE(r.passed) << r.detail;
      EXPECT_NEAR(r.positive_bias_counts.x(), 452, 1) << r.detail;
      EXPECT_NEAR(r.negative_bias_counts.z(), -421, 1) << r.detail;
    }
  }
  // A sensor frame defined with x reversed against the chip: still healthy, and said so.
  device.reset();
  auto sc = quiet_config();
  start(sc);
  SensorConfig c = driver_config();
  c.axes.sign = {-1, 1, 1};
  const SelfTestResult r = run_self_test(c);
  EXPECT_TRUE(r.passed) << r.detail;
  EXPECT_NEAR(r.positive_bias_counts.x(), -452, 1);
  EXPECT_NE(r.detail.find("x -452/+45"), std::string::npos) << r.detail;  // +452 or +453: two roundings
  EXPECT_NE(r.detail.find("ok, reversed (+ bias reads negative in the sensor frame); y +452/-45"), std::string::npos)
      << r.detail;
}

TEST_F(SelfTest, ADeadAxisFailsNamingIt) {
  auto sc = noisy_config();
  sc.dead_axis = {false, false, true};  // chip Z reads nothing
  start(sc);
  const SelfTestResult r = run_self_test(driver_config());
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.detail.find("z +0/+0 FAIL: no bias shows (a dead axis or strap)"), std::string::npos) << r.detail;
  EXPECT_EQ(r.detail.find("FAIL"), r.detail.rfind("FAIL")) << r.detail;  // only z
}

TEST_F(SelfTest, ASaturatedBiasReadingRaisesTheGainAndScalesTheLimits) {
  auto sc = quiet_config();
  sc.truth = calibration::Constants::identity();  // linear far beyond 60 uT
  start(sc);
  // x about 450 uT: at 390 LSb/Ga the biased acquisition (5.66 Ga) passes 2047 counts; at 330 not.
  world.set_drive_current(Vec3(10.5, 0, 0));
  clock.advance(100ms);
  ASSERT_GT(world.field_in_sensor_frame_ut().x(), 2047.0 / 390 * 100 - 116);
  ASSERT_LT(world.field_in_sensor_frame_ut().x(), 2047.0 / 330 * 100 - 116);
  const SelfTestResult r = run_self_test(driver_config());
  EXPECT_TRUE(r.passed) << r.detail;
  EXPECT_NE(r.detail.find("gain 330 must read 206..487"), std::string::npos) << r.detail;
  EXPECT_NEAR(r.positive_bias_counts.x(), 1.16 * 330, 1);
}

TEST_F(SelfTest, SaturatedAtEveryGainFailsSayingWhatToDo) {
  auto sc = quiet_config();
  sc.truth = calibration::Constants::identity();
  start(sc);
  world.set_drive_current(Vec3(22.0, 0, 0));  // x about 900 uT: saturates even at 230 LSb/Ga
  clock.advance(100ms);
  const SelfTestResult r = run_self_test(driver_config());
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.detail.find("saturate (-4096) at every gain down to 230 LSb/Ga"), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("switch the coils off"), std::string::npos) << r.detail;
}

}  // namespace

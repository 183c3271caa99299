// The HMC5883L bridge driver against the simulated bridge on a pseudo-terminal.
#include <cmath>
#include <thread>

#include "hardware/hardware_error.hpp"
#include "sim_serial_fixture.hpp"

namespace {

using namespace helmcal;
using namespace std::chrono_literals;
using namespace helmcal::hardware;
using helmcal::test::SimSensorFixture;

using BridgeTest = SimSensorFixture;

TEST_F(BridgeTest, CountsAndFieldFollowTheTruthModelAndGain) {
  const auto sc = quiet_config();
  start(sc);
  for (const int gain : {1090, 390}) {
    SensorConfig c = driver_config();
    c.gain_lsb_per_gauss = gain;
    Hmc5883lBridge bridge(c);
    EXPECT_NE(bridge.open().find("HMC5883L-BRIDGE"), std::string::npos);
    const Vec3 expected = expected_counts(sc, gain);
    bridge.read(500ms);  // the first line after opening may predate the new gain
    for (int i = 0; i < 5; ++i) {
      const MagSample s = bridge.read(500ms);
      EXPECT_FALSE(s.overflow);
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(s.raw[static_cast<std::size_t>(a)], expected[a]) << "gain " << gain << " axis " << a;
        EXPECT_NEAR(s.field_ut[a], expected[a] * 100.0 / gain, 1e-9);
      }
    }
    EXPECT_GE(bridge.stats().samples, 5u);
    EXPECT_EQ(bridge.stats().garbage_lines, 0u);
    bridge.close();
  }
}

TEST_F(BridgeTest, AxisOrderAndSignsAreConfigurable) {
  auto sc = quiet_config();
  sc.emit_order = {1, 0, 2};  // a bridge that sends y, x, z
  sc.emit_sign = {1, -1, 1};  // with x reversed
  start(sc);
  const Vec3 expected = expected_counts(sc, 1090);
  SensorConfig c = driver_config();
  c.axes.order = {1, 0, 2};
  c.axes.sign = {1, -1, 1};
  Hmc5883lBridge bridge(c);
  bridge.open();
  const MagSample s = bridge.read(500ms);
  EXPECT_EQ(s.raw[0], expected.x());
  EXPECT_EQ(s.raw[1], expected.y());
  EXPECT_EQ(s.raw[2], expected.z());
  bridge.close();
  // The wrong order swaps the axes: the config matters.
  Hmc5883lBridge wrong(driver_config());  // default X, Z, Y
  wrong.open();
  const MagSample w = wrong.read(500ms);
  EXPECT_EQ(w.raw[0], expected.y());   // line value 0 is y
  EXPECT_EQ(w.raw[1], expected.z());
  EXPECT_EQ(w.raw[2], -expected.x());
}

TEST_F(BridgeTest, BeyondTheAdcIsFlaggedOverflowNotBeyondTheRecommendedRange) {
  start(quiet_config());
  SensorConfig c = driver_config();
  c.gain_lsb_per_gauss = 1370;  // recommended range 0.88 Ga; the ADC's 2047 counts are 1.49 Ga
  Hmc5883lBridge bridge(c);
  bridge.open();
  // x: 20 + 100 uT, past the recommended range but inside the ADC: a valid reading.
  world.set_drive_current(Vec3(2.5, 0, 0));
  clock.advance(50ms);
  bridge.flush();
  bridge.read(500ms);
  const MagSample within = bridge.read(500ms);
  EXPECT_FALSE(within.overflow);
  EXPECT_GT(within.raw[0], 1370);
  EXPECT_LE(within.raw[0], 2047);
  world.set_drive_current(Vec3(4.0, 0, 0));  // x: 20 + 160 uT, 2466 counts: beyond the ADC
  clock.advance(50ms);                       // ten L/R time constants
  bridge.flush();
  bridge.read(500ms);
  const MagSample s = bridge.read(500ms);
  EXPECT_TRUE(s.overflow);
  EXPECT_EQ(s.raw[0], kHmcOverflow);
  EXPECT_TRUE(std::isnan(s.field_ut.x()));
  EXPECT_TRUE(std::isfinite(s.field_ut.y()));
  EXPECT_NE(s.raw[1], kHmcOverflow);
}

// read_after(t) returns the first sample whose line began after t: those that waited in the
// line's buffer, measured before the field changed, are passed over (and are not bad lines),
// where read() returns them as they come.
TEST_F(BridgeTest, ReadAfterPassesOverSamplesThatWaitedInTheBuffer) {
  start(quiet_config());  // 200 Hz, no noise: equal fields give equal counts
  Hmc5883lBridge bridge(driver_config());
  bridge.open();
  const MagSample ambient = bridge.read(500ms);
  std::this_thread::sleep_for(100ms);  // about 20 samples of the ambient field wait, unread
  world.set_drive_current(Vec3(1.0, 0, 0));  // x: +40 uT
  clock.advance(50ms);                       // ten L/R time constants on the world's clock
  const auto settled = real_clock().now();
  const MagSample stale = bridge.read(500ms);
  EXPECT_LT(stale.arrived_after, settled);
  EXPECT_EQ(stale.raw[0], ambient.raw[0]) << "read() gives what waited: measured before the change";
  const MagSample fresh = bridge.read_after(settled, 500ms);
  EXPECT_GE(fresh.arrived_after, settled);
  EXPECT_GT(fresh.raw[0] - ambient.raw[0], 300) << "40 uT more on x at 1090 LSb/Ga";
  EXPECT_EQ(bridge.stats().garbage_lines, 0u);
}

TEST_F(BridgeTest, SelfTestPassesOnAHealthyChip) {
  start(quiet_config());
  Hmc5883lBridge bridge(driver_config());
  bridge.open();
  const SelfTestResult r = bridge.self_test();
  EXPECT_TRUE(r.passed) << r.detail;
  // 1.16 Ga at 390 LSB/Ga = 452 counts on x, in the sensor frame.
  EXPECT_NEAR(r.positive_bias_counts.x(), 452, 2);
  EXPECT_NEAR(r.negative_bias_counts.z(), -421, 2);
  // The configured gain is back afterwards.
  bridge.read(500ms);
  const MagSample s = bridge.read(500ms);
  EXPECT_EQ(s.raw[0], expected_counts(quiet_config(), 1090).x());
}

TEST_F(BridgeTest, SelfTestFailsWhenTheBiasDoesNotShow) {
  auto sc = quiet_config();
  sc.self_test_bias_gauss = Vec3(1.16, 0.2, 1.08);  // y strap broken
  start(sc);
  Hmc5883lBridge bridge(driver_config());
  bridge.open();
  const SelfTestResult r = bridge.self_test();
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.detail.find("y +78/-78 FAIL"), std::string::npos) << r.detail;
  // Only y fails: x and z show their bias.
  EXPECT_EQ(r.detail.find("FAIL"), r.detail.rfind("FAIL")) << r.detail;
  EXPECT_NEAR(r.positive_bias_counts.x(), 452, 2);
}

TEST_F(BridgeTest, ARefusedSettingIsAHardwareErrorNamingIt) {
  start(quiet_config());
  SensorConfig c = driver_config();
  c.averaging = 3;  // not checked here, as a config file would be: the bridge must refuse it
  Hmc5883lBridge bridge(c);
  try {
    bridge.open();
    FAIL() << "opened with averaging 3";
  } catch (const HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("refused 'AVG 3'"), std::string::npos) << e.what();
  }
}

TEST_F(BridgeTest, NoBridgeOnTheLineIsAClearErrorInBoundedTime) {
  start(quiet_config());
  device->set_faults({.stalled = true});
  SensorConfig c = driver_config();
  c.open_timeout = 300ms;
  Hmc5883lBridge bridge(c);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    bridge.open();
    FAIL() << "opened a silent line";
  } catch (const HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find(device->path()), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("baud rate"), std::string::npos);
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
}

}  // namespace

// The reference magnetometer driver: line formats, units, and against the simulated reference.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/line_checksum.hpp"
#include "hardware/serial/reference_magnetometer.hpp"
#include "hardware/sim/sim_reference.hpp"

namespace {

using namespace std::chrono_literals;
using namespace helmcal::hardware;
using helmcal::sim::SimReferenceConfig;
using helmcal::sim::SimReferenceDevice;
using helmcal::ManualClock;
using helmcal::sim::World;
using helmcal::sim::WorldConfig;

TEST(ReferenceLine, DefaultProtocolWithChecksum) {
  ReferenceConfig c;
  const std::regex none;
  const auto v = parse_reference_line(c, none, with_checksum("R,20123.4,-1502.1,43512.9"));
  ASSERT_TRUE(v.has_value());
  EXPECT_DOUBLE_EQ(v->x(), 20123.4);
  EXPECT_DOUBLE_EQ(v->y(), -1502.1);
  EXPECT_DOUBLE_EQ(v->z(), 43512.9);
  EXPECT_FALSE(parse_reference_line(c, none, "R,20123.4,-1502.1,43512.9").has_value());          // no checksum
  EXPECT_FALSE(parse_reference_line(c, none, with_checksum("R,20123.4,-1502.1")).has_value());   // short
  EXPECT_FALSE(parse_reference_line(c, none, with_checksum("R,20123.4,abc,1.0")).has_value());   // not a number
  EXPECT_FALSE(parse_reference_line(c, none, with_checksum("Q,1.0,2.0,3.0")).has_value());       // wrong tag
  EXPECT_FALSE(parse_reference_line(c, none, with_checksum("R,nan,2.0,3.0")).has_value());       // not finite
}

TEST(ReferenceLine, WhitespaceFieldsAxisOrderAndSigns) {
  ReferenceConfig c;
  c.checksum = false;
  c.separator = " ";
  c.tag = "";
  c.field_count = 0;
  c.fields = {1, 2, 3};
  c.axes.order = {2, 0, 1};  // the line says z, x, y
  c.axes.sign = {-1, 1, 1};
  const auto v = parse_reference_line(c, std::regex(), "12:00:01   30.5\t10.25  -20 T=23.1");
  ASSERT_TRUE(v.has_value());
  EXPECT_DOUBLE_EQ(v->z(), -30.5);
  EXPECT_DOUBLE_EQ(v->x(), 10.25);
  EXPECT_DOUBLE_EQ(v->y(), -20);
}

TEST(ReferenceLine, RegexFormat) {
  ReferenceConfig c;
  c.checksum = false;
  c.format = "regex";
  c.regex = R"(X=(\S+) Y=(\S+) Z=(\S+) uT)";
  const std::regex re(c.regex);
  const auto v = parse_reference_line(c, re, "X=1.5 Y=-2 Z=+3e1 uT");
  ASSERT_TRUE(v.has_value());
  EXPECT_DOUBLE_EQ(v->x(), 1.5);
  EXPECT_DOUBLE_EQ(v->y(), -2);
  EXPECT_DOUBLE_EQ(v->z(), 30);
  EXPECT_FALSE(parse_reference_line(c, re, "X=1.5 Y=-2 Z=3 nT").has_value());
}

TEST(FieldUnits, ConvertToMicrotesla) {
  EXPECT_DOUBLE_EQ(48000 * to_ut(FieldUnit::nT), 48.0);
  EXPECT_DOUBLE_EQ(480 * to_ut(FieldUnit::mG), 48.0);
  EXPECT_DOUBLE_EQ(48 * to_ut(FieldUnit::uT), 48.0);
}

struct SimReference : ::testing::Test {
  ManualClock clock;  // the world's time: advance() settles the coils without a sleep
  World world{WorldConfig{}, clock};
  std::unique_ptr<SimReferenceDevice> device;
  void start(SimReferenceConfig c) {
    device = std::make_unique<SimReferenceDevice>(world, c);
    device->start();
  }
  ReferenceConfig driver_config() const {
    ReferenceConfig c;
    c.serial.path = device->path();
    c.open_timeout = 1000ms;
    c.reconnect_delay = 20ms;
    return c;
  }
};

TEST_F(SimReference, StreamsTheCentreFieldPlusItsOffsetInNanotesla) {
  SimReferenceConfig sc;
  sc.noise_ut = 0;
  sc.rate_hz = 100;
  start(sc);
  ReferenceMagnetometer ref(driver_config());
  EXPECT_NE(ref.open().find("VEMA-SIM"), std::string::npos);
  const Vec3 expected = world.config().earth_field_ut + sc.offset_ut;
  for (int i = 0; i < 5; ++i) {
    const MagSample s = ref.read(500ms);
    EXPECT_NEAR((s.field_ut - expected).norm(), 0.0, 0.0002);  // printed to 0.1 nT
    EXPECT_NEAR(s.raw[2], expected.z() * 1000, 1.0);           // raw in the device's unit, nT
  }
  EXPECT_EQ(ref.stats().samples, 5u);
  EXPECT_EQ(ref.stats().garbage_lines, 0u);
  // The coils move the field: the reference follows.
  world.set_drive_current(Vec3(0.5, 0, 0));
  clock.advance(60ms);  // tau 5 ms: settled
  ref.flush();
  ref.read(500ms);  // may have been measured before the flush took effect
  const MagSample moved = ref.read(500ms);
  EXPECT_NEAR(moved.field_ut.x(), expected.x() + 20.0, 0.01);
}

TEST_F(SimReference, PolledWithAQueryWhenNotStreaming) {
  SimReferenceConfig sc;
  sc.streaming = false;
  sc.noise_ut = 0;
  start(sc);
  ReferenceConfig c = driver_config();
  ReferenceMagnetometer silent(c);
  silent.open();
  EXPECT_THROW(silent.read(150ms), HardwareError);  // nothing streams and nobody asks
  EXPECT_EQ(silent.stats().timeouts, 1u);
  silent.close();
  c.query = "Q";
  c.query_period = 50ms;
  ReferenceMagnetometer polled(c);
  polled.open();
  const MagSample s = polled.read(500ms);
  EXPECT_NEAR(s.field_ut.z(), world.config().earth_field_ut.z() + sc.offset_ut.z(), 0.001);
}

TEST_F(SimReference, NoIdentificationIsAClearError) {
  SimReferenceConfig sc;
  start(sc);
  ReferenceConfig c = driver_config();
  c.identify_command = "WHO";
  c.identify_reply = "#IAM";
  c.open_timeout = 300ms;
  ReferenceMagnetometer ref(c);
  try {
    ref.open();
    FAIL() << "opened without identification";
  } catch (const HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find(device->path()), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("identify_command"), std::string::npos);
  }
}

}  // namespace

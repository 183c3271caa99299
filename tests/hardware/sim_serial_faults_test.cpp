// Every serial fault of the simulated instruments ends in a skip-and-count or a clear error,
// within a bounded time.
#include <filesystem>
#include <thread>

#include "hardware/hardware_error.hpp"
#include "hardware/serial/reference_magnetometer.hpp"
#include "hardware/sim/sim_reference.hpp"
#include "sim_serial_fixture.hpp"

namespace {

using namespace helmcal;
using namespace std::chrono_literals;
using namespace helmcal::hardware;
using helmcal::test::SimSensorFixture;

using SerialFaultsTest = SimSensorFixture;

TEST_F(SerialFaultsTest, GarbageAndPartialLinesAreSkippedAndCounted) {
  auto sc = quiet_config();
  sc.seed = 7;
  start(sc);
  Hmc5883lBridge bridge(driver_config());
  bridge.open();
  device->set_faults({.garbage_probability = 0.3, .partial_probability = 0.2});
  const Vec3 expected = expected_counts(sc, 1090);
  for (int i = 0; i < 40; ++i) {
    const MagSample s = bridge.read(1000ms);
    // The checksum keeps merged partial lines out: every accepted sample is exact.
    EXPECT_EQ(s.raw[0], expected.x());
    EXPECT_EQ(s.raw[1], expected.y());
    EXPECT_EQ(s.raw[2], expected.z());
  }
  EXPECT_GT(bridge.stats().garbage_lines, 5u);
  EXPECT_EQ(bridge.stats().samples, 40u);
}

TEST_F(SerialFaultsTest, TooManyBadLinesInARowIsAnError) {
  auto sc = quiet_config();
  sc.checksum = false;  // every sample now fails the driver's check
  start(sc);
  SensorConfig c = driver_config();
  c.max_consecutive_bad_lines = 5;
  Hmc5883lBridge bridge(c);
  bridge.open();
  try {
    bridge.read(2000ms);
    FAIL() << "accepted lines without checksum";
  } catch (const HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("6 bad lines in a row"), std::string::npos) << e.what();
  }
  EXPECT_EQ(bridge.stats().garbage_lines, 6u);
}

TEST_F(SerialFaultsTest, AStallIsATimeoutErrorAndTheStreamResumes) {
  start(quiet_config());
  Hmc5883lBridge bridge(driver_config());
  bridge.open();
  device->set_faults({.stalled = true});
  // A line the device wrote just before the stall may still be on its way through the kernel's
  // pty buffers, where no condition shows it: give it time to land, so the flush drops it.
  std::this_thread::sleep_for(20ms);
  bridge.flush();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(bridge.read(150ms), HardwareError);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  EXPECT_EQ(bridge.stats().timeouts, 1u);
  device->set_faults({});
  EXPECT_NO_THROW(bridge.read(500ms));
}

TEST_F(SerialFaultsTest, OverflowOnDemandFlagsEveryAxis) {
  start(quiet_config());
  Hmc5883lBridge bridge(driver_config());
  bridge.open();
  device->set_faults({.overflow = true});
  std::this_thread::sleep_for(20ms);
  bridge.flush();
  bridge.read(500ms);
  const MagSample s = bridge.read(500ms);
  EXPECT_TRUE(s.overflow);
  EXPECT_EQ(s.raw, (std::array<std::int32_t, 3>{kHmcOverflow, kHmcOverflow, kHmcOverflow}));
}

TEST_F(SerialFaultsTest, UnpluggedForGoodIsAnErrorAfterBoundedRetries) {
  start(quiet_config());
  SensorConfig c = driver_config();
  c.reconnect_attempts = 2;
  Hmc5883lBridge bridge(c);
  bridge.open();
  device->set_faults({.unplugged = true});
  const auto t0 = std::chrono::steady_clock::now();
  try {
    for (int i = 0; i < 1000; ++i) bridge.read(500ms);
    FAIL() << "read from an unplugged device";
  } catch (const HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("reopen attempts"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
}

TEST_F(SerialFaultsTest, ReplugIsFoundAgainThroughTheStableLink) {
  auto sc = quiet_config();
  sc.link_path = unique_link();
  start(sc);
  SensorConfig c = driver_config();
  ASSERT_EQ(c.serial.path, sc.link_path);
  c.reconnect_attempts = 10;
  c.reconnect_delay = 30ms;
  Hmc5883lBridge bridge(c);
  bridge.open();
  bridge.read(500ms);
  device->set_faults({.unplugged = true});
  std::thread replug([&] {
    std::this_thread::sleep_for(150ms);
    device->set_faults({});
  });
  const Vec3 expected = expected_counts(sc, 1090);
  MagSample s;
  for (int i = 0; i < 50; ++i) s = bridge.read(1000ms);  // spans the unplug
  replug.join();
  EXPECT_GE(bridge.stats().reconnects, 1u);
  EXPECT_EQ(s.raw[0], expected.x());
  device->stop();
  EXPECT_FALSE(std::filesystem::exists(sc.link_path));
}

TEST(SimReferenceFaults, GarbageIsCountedAndStallIsAnError) {
  sim::World world{sim::WorldConfig{}};
  sim::SimReferenceConfig sc;
  sc.rate_hz = 200;
  sc.faults.garbage_probability = 0.5;
  sim::SimReferenceDevice device(world, sc);
  device.start();
  ReferenceConfig c;
  c.serial.path = device.path();
  c.open_timeout = 1000ms;
  ReferenceMagnetometer ref(c);
  ref.open();
  for (int i = 0; i < 20; ++i) {
    const MagSample s = ref.read(500ms);
    EXPECT_NEAR(s.field_ut.x(), world.config().earth_field_ut.x() + sc.offset_ut.x(), 0.1);
  }
  EXPECT_GT(ref.stats().garbage_lines, 2u);
  device.set_faults({.stalled = true});
  std::this_thread::sleep_for(20ms);
  ref.flush();
  EXPECT_THROW(ref.read(100ms), HardwareError);
}

}  // namespace

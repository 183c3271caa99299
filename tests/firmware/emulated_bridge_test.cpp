// The real bridge firmware (build/firmware/hmc5883l_bridge.elf) running as an ATmega328P in
// simavr, with the datasheet's chip (Hmc5883lChip) on its I2C bus and its UART on a pty, driven
// by the project's own driver.
#include <array>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <random>

#include <gtest/gtest.h>

#include "calibration/constants.hpp"
#include "common/clock.hpp"
#include "hardware/hardware_error.hpp"
#include "hardware/serial/hmc5883l_bridge.hpp"
#include "hardware/sim/world.hpp"
#include "hardware/sim_avr/emulated_bridge.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using namespace std::chrono_literals;
using namespace helmcal;
using namespace helmcal::hardware;
using sim_avr::BusChip;
using sim_avr::EmulatedBridge;
using sim_avr::EmulatedBridgeConfig;

constexpr std::array<double, 3> kEarthGauss{0.20, 0.015, 0.435};

EmulatedBridgeConfig firmware(BusChip chip = BusChip::hmc5883l) {
  EmulatedBridgeConfig c;
  c.elf_path = sim_avr::built_firmware_elf();
  c.chip = chip;
  c.field_gauss = [] { return kEarthGauss; };
  return c;
}

SensorConfig driver_config(const std::string& path) {
  SensorConfig c;
  c.serial.path = path;
  c.rate_hz = 75;  // the chip's fastest rate; the firmware accepts only the chip's rates
  c.open_timeout = 5000ms;
  c.command_timeout = 1000ms;
  return c;
}

TEST(EmulatedFirmware, IdentifiesTheChipAndStreamsItsCountsInXZYOrder) {
  auto c = firmware();
  const helmcal::test_support::TempDir by_id("by-id");
  c.link_path = (by_id.path() / "usb-Arduino_Nano").string();  // opened through a link, like /dev/serial/by-id/
  EmulatedBridge emu(c);
  emu.start();
  Hmc5883lBridge bridge(driver_config(emu.path()));
  EXPECT_NE(bridge.open().find("CHIP=H43"), std::string::npos);
  for (int i = 0; i < 5; ++i) {
    const MagSample s = bridge.read(1000ms);
    EXPECT_FALSE(s.overflow);
    EXPECT_EQ(s.raw[0], 218);  // 0.2 Ga at 1090 LSb/Ga
    EXPECT_EQ(s.raw[1], 16);
    EXPECT_EQ(s.raw[2], 474);
  }
  bridge.close();
}

TEST(EmulatedFirmware, AClipBeyondTheAdcIsOverflowAndGainChangesApply) {
  auto c = firmware();
  c.field_gauss = [] { return std::array<double, 3>{1.9, 0.015, 0.435}; };  // x: 2071 counts at 1090
  EmulatedBridge emu(c);
  emu.start();
  SensorConfig dc = driver_config(emu.path());
  Hmc5883lBridge at_1090(dc);
  at_1090.open();
  const MagSample over = at_1090.read(1000ms);
  EXPECT_TRUE(over.overflow);
  EXPECT_EQ(over.raw[0], kHmcOverflow);
  EXPECT_EQ(over.raw[2], 474);
  at_1090.close();
  dc.gain_lsb_per_gauss = 820;
  Hmc5883lBridge at_820(dc);
  at_820.open();
  const MagSample s = at_820.read(1000ms);
  EXPECT_FALSE(s.overflow);
  EXPECT_EQ(s.raw[0], 1558);  // 1.9 Ga * 820
}

// A lab field of 50 uT in the coil frame, turned with the fixture, with the paper's noise.
struct Lab {
  ManualClock clock;
  sim::World world;
  std::mutex mutex;
  std::mt19937_64 rng{7};
  explicit Lab(const Vec3& earth_ut) : world(config(earth_ut), clock) {}
  static sim::WorldConfig config(const Vec3& earth_ut) {
    sim::WorldConfig w;
    w.earth_field_ut = earth_ut;
    return w;
  }
  std::function<std::array<double, 3>()> field() {
    return [this] {
      const std::lock_guard lock(mutex);
      std::normal_distribution<double> noise(0.0, 0.15);
      const Vec3 f = world.field_in_sensor_frame_ut();
      return std::array<double, 3>{(f.x() + noise(rng)) / 100, (f.y() + noise(rng)) / 100, (f.z() + noise(rng)) / 100};
    };
  }
  void turn(Orientation o) {
    const std::lock_guard lock(mutex);
    world.set_orientation(o);
  }
};

TEST(EmulatedFirmware, SelfTestPassesInEveryOrientationWith50uTAmbient) {
  Lab lab(Vec3(30.0, 0.0, -40.0));
  auto c = firmware();
  c.field_gauss = lab.field();
  EmulatedBridge emu(c);
  emu.start();
  Hmc5883lBridge bridge(driver_config(emu.path()));
  bridge.open();
  for (const Orientation o : {Orientation::initial, Orientation::z180, Orientation::y180, Orientation::x180}) {
    lab.turn(o);
    const SelfTestResult r = bridge.self_test();
    EXPECT_TRUE(r.passed) << to_string(o) << ": " << r.detail;
    EXPECT_NEAR(r.positive_bias_counts.x(), 452, 3) << r.detail;
    EXPECT_NEAR(r.negative_bias_counts.y(), -452, 3) << r.detail;
    EXPECT_NEAR(r.positive_bias_counts.z(), 421, 3) << r.detail;
  }
  // The configured gain is back: normal counts of the last orientation's field.
  const MagSample s = bridge.read(1000ms);
  EXPECT_FALSE(s.overflow);
  EXPECT_NEAR(s.field_ut.norm(), 50.0, 1.0);
  bridge.close();
}

TEST(EmulatedFirmware, SelfTestPassesWithReversedAndReorderedAxesConfigured) {
  EmulatedBridge emu(firmware());
  emu.start();
  SensorConfig c = driver_config(emu.path());
  c.axes.order = {1, 0, 2};  // a satellite frame that is not the chip's
  c.axes.sign = {-1, 1, -1};
  Hmc5883lBridge bridge(c);
  bridge.open();
  const SelfTestResult r = bridge.self_test();
  EXPECT_TRUE(r.passed) << r.detail;
  EXPECT_NE(r.detail.find("reversed"), std::string::npos) << r.detail;
  // Line value 0 (chip X, +452), reversed, is sensor y; line value 1 (chip Z, +421) is sensor x.
  EXPECT_NEAR(r.positive_bias_counts.y(), -452, 1);
  EXPECT_NEAR(r.positive_bias_counts.x(), 421, 1);
  EXPECT_NEAR(r.positive_bias_counts.z(), -452, 1);
  bridge.close();
}

TEST(EmulatedFirmware, ADeadAxisFailsTheSelfTestNamingIt) {
  auto c = firmware();
  c.hmc.dead_axis = {false, true, false};
  EmulatedBridge emu(c);
  emu.start();
  Hmc5883lBridge bridge(driver_config(emu.path()));
  bridge.open();
  const SelfTestResult r = bridge.self_test();
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.detail.find("y +0/+0 FAIL: no bias shows (a dead axis or strap)"), std::string::npos) << r.detail;
  EXPECT_EQ(r.detail.find("FAIL"), r.detail.rfind("FAIL")) << r.detail;
  bridge.close();
}

TEST(EmulatedFirmware, ACloneThatNeverSetsReadyIsReadByTime) {
  auto c = firmware();
  c.hmc.sets_ready_bit = false;
  EmulatedBridge emu(c);
  emu.start();
  Hmc5883lBridge bridge(driver_config(emu.path()));
  bridge.open();
  for (int i = 0; i < 3; ++i) {
    const MagSample s = bridge.read(1000ms);
    EXPECT_EQ(s.raw[0], 218);
    EXPECT_EQ(s.raw[2], 474);
  }
  bridge.close();
}

TEST(EmulatedFirmware, AQmc5883lIsNamedAndRefused) {
  EmulatedBridge emu(firmware(BusChip::qmc5883l));
  emu.start();
  Hmc5883lBridge bridge(driver_config(emu.path()));
  try {
    bridge.open();
    FAIL() << "opened a QMC5883L as an HMC5883L";
  } catch (const HardwareError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the bridge found no HMC5883L: 'CHIP QMC5883L at 0x0D:"), std::string::npos) << what;
    EXPECT_NE(what.find("GY-271"), std::string::npos) << what;
  }
}

TEST(EmulatedFirmware, NoChipOnTheBusIsNamed) {
  EmulatedBridge emu(firmware(BusChip::none));
  emu.start();
  Hmc5883lBridge bridge(driver_config(emu.path()));
  try {
    bridge.open();
    FAIL() << "opened with no chip";
  } catch (const HardwareError& e) {
    EXPECT_NE(std::string(e.what()).find("I2C no answer from the HMC5883L: check SDA, SCL and power"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace

// One chip model, two simulators: the pty simulator (sim_sensor) and the real firmware in simavr
// both read Hmc5883lChip, so the driver must see the same counts and the same self-test from both.
#include <gtest/gtest.h>

#include "calibration/constants.hpp"
#include "common/clock.hpp"
#include "hardware/serial/hmc5883l_bridge.hpp"
#include "hardware/sim/sim_sensor.hpp"
#include "hardware/sim/world.hpp"
#include "hardware/sim_avr/emulated_bridge.hpp"

namespace {

using namespace std::chrono_literals;
using namespace helmcal;
using namespace helmcal::hardware;

struct Both {
  ManualClock clock;
  sim::World world{sim::WorldConfig{}, clock};
  std::unique_ptr<sim::SimSensorDevice> pty_sim;
  std::unique_ptr<sim_avr::EmulatedBridge> firmware;

  explicit Both(int gain) {
    sim::SimSensorConfig sc;
    sc.truth = calibration::Constants::identity();  // the element sees the field as it is
    sc.noise_ut = 0;
    sc.rate_hz = 75;
    sc.gain_lsb_per_gauss = gain;
    pty_sim = std::make_unique<sim::SimSensorDevice>(world, sc);
    pty_sim->start();
    sim_avr::EmulatedBridgeConfig fc;
    fc.elf_path = sim_avr::built_firmware_elf();
    fc.field_gauss = [this] {
      const Vec3 f = world.field_in_sensor_frame_ut() / kUtPerGauss;
      return std::array<double, 3>{f.x(), f.y(), f.z()};
    };
    firmware = std::make_unique<sim_avr::EmulatedBridge>(fc);
    firmware->start();
  }
  static SensorConfig driver(const std::string& path, int gain) {
    SensorConfig c;
    c.serial.path = path;
    c.rate_hz = 75;
    c.gain_lsb_per_gauss = gain;
    c.open_timeout = 5000ms;
    c.command_timeout = 1000ms;
    return c;
  }
};

TEST(OneChipModel, ThePtySimulatorAndTheFirmwareGiveTheSameCountsAndSelfTest) {
  for (const int gain : {1370, 390}) {
    Both lab(gain);
    lab.world.set_drive_current(Vec3(0.5, -1.2, 2.0));  // a field that is not the Earth's alone
    lab.clock.advance(100ms);
    Hmc5883lBridge from_pty(Both::driver(lab.pty_sim->path(), gain));
    Hmc5883lBridge from_firmware(Both::driver(lab.firmware->path(), gain));
    from_pty.open();
    from_firmware.open();
    const MagSample a = from_pty.read(1000ms);
    const MagSample b = from_firmware.read(1000ms);
    EXPECT_EQ(a.raw, b.raw) << "gain " << gain;
    EXPECT_EQ(a.overflow, b.overflow) << "gain " << gain;
    const SelfTestResult sa = from_pty.self_test();
    const SelfTestResult sb = from_firmware.self_test();
    EXPECT_EQ(sa.passed, sb.passed);
    EXPECT_EQ(sa.detail, sb.detail);
    EXPECT_EQ(sa.positive_bias_counts, sb.positive_bias_counts);
    from_pty.close();
    from_firmware.close();
  }
}

}  // namespace

#pragma once
// A world and a simulated HMC5883L bridge on a pseudo-terminal, with a driver config matching it.
#include <unistd.h>

#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "calibration/inverse_model.hpp"
#include "common/clock.hpp"
#include "hardware/serial/hmc5883l_bridge.hpp"
#include "hardware/sim/sim_sensor.hpp"
#include "tests/support/temp_dir.hpp"

namespace helmcal::test {

using namespace std::chrono_literals;

struct SimSensorFixture : ::testing::Test {
  // The world's time is the test's: clock.advance() settles the coils (L/R) without a sleep.
  ManualClock clock;
  sim::World world;
  explicit SimSensorFixture(sim::WorldConfig world_config = {}) : world(world_config, clock) {}
  std::unique_ptr<sim::SimSensorDevice> device;

  // Fast and noiseless unless a test says otherwise, so expected counts are exact.
  static sim::SimSensorConfig quiet_config() {
    sim::SimSensorConfig c;
    c.noise_ut = 0;
    c.rate_hz = 200;
    return c;
  }
  // A path for the device's stable link, in the fixture's scratch folder.
  std::string unique_link() {
    static int n = 0;
    return (links.path() / ("sensor-" + std::to_string(++n))).string();
  }
  test_support::TempDir links{"sensor-links"};
  void start(sim::SimSensorConfig c) {
    device = std::make_unique<sim::SimSensorDevice>(world, c);
    device->start();
  }
  hardware::SensorConfig driver_config() const {
    hardware::SensorConfig c;
    c.serial.path = device->path();
    c.rate_hz = 200;
    c.open_timeout = 1000ms;
    c.command_timeout = 200ms;
    c.reconnect_delay = 20ms;
    return c;
  }
  // The counts the chip gives for the world's field at `gain`, in chip axis order (x, y, z).
  hardware::Vec3 expected_counts(const sim::SimSensorConfig& c, int gain) const {
    const hardware::Vec3 f = world.field_in_sensor_frame_ut();
    const hardware::Vec3 raw_ut = calibration::distort(c.truth, f / c.truth_field_ut) * c.truth_field_ut;
    return (raw_ut / hardware::kUtPerGauss * gain).array().round();
  }
};

}  // namespace helmcal::test

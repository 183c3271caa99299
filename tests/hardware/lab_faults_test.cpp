// Fault commands of the simulation control take effect on what the real drivers see.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "hardware/hardware_error.hpp"
#include "hardware/assembly/lab.hpp"
#include "hardware/assembly/lab_with_operator.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "hardware/sim/sim_control_client.hpp"

namespace {

using namespace helmcal;
using namespace std::chrono_literals;
using hardware::Vec3;

class LabFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    auto config = hardware::load_lab_config(std::string(HELMCAL_SOURCE_DIR) + "/config/simulated.yaml");
    // Short timeouts so each fault ends quickly.
    config.supply.link.response_timeout = 50ms;
    config.supply.link.retries = 1;
    config.supply.link.reconnect_attempts = 1;
    config.supply.link.reconnect_backoff = 10ms;
    lab = std::make_unique<sim::SimulatedLab>(config);
    lab->start();
    drivers = sim::make_lab_with_operator(lab->lab_config());
    control = std::make_unique<sim::SimControlClient>(lab->endpoints().control);
  }
  std::unique_ptr<sim::SimulatedLab> lab;
  hardware::Lab drivers;
  std::unique_ptr<sim::SimControlClient> control;
};

TEST_F(LabFaults, DroppedRepliesFailTheDriverClearlyAndClearingRecovers) {
  drivers.supply->configure();
  control->command("fault modbus drop=1");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(drivers.supply->read_currents(), hardware::HardwareError);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);  // bounded, never a hang
  EXPECT_GT(lab->modbus_stats().dropped, 0u);
  control->clear_faults();
  Vec3 readback = Vec3::Constant(99.0);
  // The driver may need its reconnect: allow a couple of attempts.
  for (int i = 0; i < 3 && readback.x() == 99.0; ++i) {
    try {
      readback = drivers.supply->read_currents();
    } catch (const hardware::HardwareError&) {
    }
  }
  EXPECT_LT(readback.norm(), 0.01);
}

TEST_F(LabFaults, ClosedConnectionIsSurvivedByReconnecting) {
  drivers.supply->configure();
  const auto before = lab->modbus_stats().connections;
  control->close_modbus_connections();
  EXPECT_NO_THROW(drivers.supply->read_currents());
  EXPECT_GT(lab->modbus_stats().connections, before);
}

TEST_F(LabFaults, SupplyTripIsReportedByTheDriver) {
  drivers.supply->configure();
  control->trip_supply(0);
  const auto status = drivers.supply->status();
  EXPECT_FALSE(status.outputs_on);
  ASSERT_EQ(status.faults.size(), 1u);
  EXPECT_EQ(status.faults[0].rfind("over-current trip", 0), 0u) << status.faults[0];
}

TEST_F(LabFaults, UnplugRemovesTheDeviceAndReplugBringsItBack) {
  const std::string path = lab->endpoints().sensor;
  ASSERT_TRUE(std::filesystem::exists(path));
  sim::SimSerialFaults f;
  f.unplugged = true;
  control->set_serial_faults("sensor", f);
  // The device thread removes its link on its own schedule: wait for it, boundedly.
  for (int i = 0; i < 100 && std::filesystem::exists(path); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(std::filesystem::exists(path));
  f.unplugged = false;
  control->set_serial_faults("sensor", f);
  for (int i = 0; i < 100 && !std::filesystem::exists(path); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(drivers.sensor().open().empty());
}

TEST_F(LabFaults, StalledReferenceTimesOutWithAHardwareError) {
  drivers.reference->open();
  sim::SimSerialFaults f;
  f.stalled = true;
  control->set_serial_faults("reference", f);
  drivers.reference->flush();
  EXPECT_THROW(
      {
        for (int i = 0; i < 5; ++i) drivers.reference->read(200ms);
      },
      hardware::HardwareError);
  control->clear_faults();
  drivers.reference->flush();
  EXPECT_NO_THROW(drivers.reference->read(1000ms));
}

}  // namespace

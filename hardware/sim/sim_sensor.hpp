#pragma once
// The skCUBE's HMC5883L and its serial bridge, simulated on a pseudo-terminal. It speaks the
// bridge protocol of docs/protocols.md, so the real driver (Hmc5883lBridge) runs against it.
// Physics: the element sees distort(truth, M^T f / truth_field_ut) * truth_field_ut + noise (M the
// mounting rotation, f the field at the fixture); what the
// chip makes of it (gain, averaging, bias-mode differences, -4096 beyond the ADC's -2048..2047,
// X-Z-Y register order) is the register model Hmc5883lChip, the one the emulated firmware reads
// over I2C (hardware/sim_avr). This file is only the bridge: the sketch's line protocol.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "calibration/constants.hpp"
#include "hardware/sim/pty_device.hpp"
#include "hardware/sim/serial_faults.hpp"
#include "hardware/sim/world.hpp"

namespace helmcal::sim {

struct SimSensorConfig {
  calibration::Constants truth = calibration::Constants::paper_table1();
  // How the sensor is mounted: the rotation sensor -> fixture (identity: the frames agree). The
  // sensor element sees mounting^T f for the field f at the fixture. From
  // `mounting_rotation_deg: [rx, ry, rz]`: mounting = Rz(rz) Ry(ry) Rx(rx), degrees.
  Eigen::Matrix3d mounting = Eigen::Matrix3d::Identity();
  // Where the element sits: metres from the coil centre in the fixture frame (it turns with the
  // fixture). It sees the coils' field there (World::field_in_sensor_frame_at_ut).
  Vec3 position_m = Vec3::Zero();
  double truth_field_ut = 60;
  double noise_ut = 0.15;                 // per axis, 1 sigma, before on-chip averaging
  double rate_hz = 75;                    // start-up rate; RATE changes it (up to 1000 Hz here)
  int gain_lsb_per_gauss = 1090;          // start-up gain; GAIN changes it
  std::uint64_t seed = 1;
  // The order and signs the bridge forwards: line value k is chip axis emit_order[k] * emit_sign[k].
  // {0, 2, 1} is the chip's register order X, Z, Y (what the shipped sketch sends).
  std::array<int, 3> emit_order{0, 2, 1};
  std::array<int, 3> emit_sign{1, 1, 1};
  Vec3 self_test_bias_gauss{1.16, 1.16, 1.08};  // set to 0 to simulate a chip failing self-test
  std::array<bool, 3> dead_axis{false, false, false};  // chip axes X, Y, Z whose element reads 0
  bool checksum = true;                   // sample lines end in *HH
  std::string link_path;                  // optional stable symlink to the slave
  SerialFaults faults;                    // faults from the start
};

// The `simulation.sensor:` section, or one entry of `simulation.sensors:` (`section` names it in
// messages) (docs/simulation.md). Unknown keys are InputErrors; `type` is read by the caller.
SimSensorConfig parse_sim_sensor_config(const YAML::Node& node, const std::string& file,
                                        const std::string& section = "simulation.sensor");

class SimSensorDevice {
 public:
  SimSensorDevice(World& world, SimSensorConfig config);
  ~SimSensorDevice();
  SimSensorDevice(const SimSensorDevice&) = delete;
  SimSensorDevice& operator=(const SimSensorDevice&) = delete;

  void start();
  void stop();
  std::string path() const;  // e.g. /dev/pts/7 (or the link path)
  void set_faults(const SerialFaults& f);
  SerialFaults faults() const;
  const SimSensorConfig& config() const;
  // Before start(): when each sample's tick was due and when it ran (PtyDevice::observe_ticks).
  void observe_ticks(PtyDevice::TickObserver observer);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helmcal::sim

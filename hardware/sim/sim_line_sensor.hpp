#pragma once
// A second kind of magnetometer under calibration, simulated on a pseudo-terminal: a PNI RM3100
// (three magneto-inductive coils and its ASIC) behind a microcontroller that polls it and streams
// each measurement as one line in nT: `M,x,y,z*HH` (docs/protocols.md, "RM3100 line sensor").
// The lab reads it as a `type: line` sensor with `tag: M` (hardware/lab_sensors.hpp).
//
// Physics as the HMC5883L's (sim_element.hpp): the element at its position sees the world's field
// turned into its mounting and distorted by its own true constants, plus noise. What the RM3100
// adds: its counts are the field times the gain of its cycle count, so the lines step by 1/gain.
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "calibration/constants.hpp"
#include "hardware/sim/serial_faults.hpp"
#include "hardware/sim/world.hpp"

namespace helmcal::sim {

// RM3100 gain in counts per uT for the cycle counts the microcontroller may set: 50, 100, 200
// (PNI "RM3100 Geomagnetic Sensor" datasheet / user manual, table of cycle count against gain:
// 20, 38 and 75 LSB/uT). 0 for another cycle count.
double rm3100_gain_lsb_per_ut(int cycle_count);

struct SimLineSensorConfig {
  calibration::Constants truth = calibration::Constants::paper_table1();
  Eigen::Matrix3d mounting = Eigen::Matrix3d::Identity();  // sensor -> fixture, as SimSensorConfig's
  Vec3 position_m = Vec3::Zero();                           // fixture frame, from the coil centre
  double truth_field_ut = 60;
  // Per axis, 1 sigma. The datasheet gives ~15 nT of noise at cycle count 200 (same table).
  double noise_ut = 0.015;
  double rate_hz = 40;          // the microcontroller's polling rate; RATE changes it
  int cycle_count = 200;        // the RM3100's default (datasheet: CCR registers reset to 200)
  std::uint64_t seed = 3;
  bool checksum = true;         // sample lines end in *HH (XOR of the bytes before '*')
  bool streaming = true;        // STREAM OFF leaves only the replies to Q
  std::string link_path;        // optional stable symlink to the slave
  SerialFaults faults;          // overflow is ignored: the RM3100 has no overflow mark
};

// One entry of `simulation.sensors:` of `type: line` (docs/simulation.md); `section` names it in
// messages. Unknown keys are InputErrors.
SimLineSensorConfig parse_sim_line_sensor_config(const YAML::Node& node, const std::string& file,
                                                 const std::string& section);

class SimLineSensorDevice {
 public:
  SimLineSensorDevice(World& world, SimLineSensorConfig config);
  ~SimLineSensorDevice();
  SimLineSensorDevice(const SimLineSensorDevice&) = delete;
  SimLineSensorDevice& operator=(const SimLineSensorDevice&) = delete;

  void start();
  void stop();
  std::string path() const;
  void set_faults(const SerialFaults& f);
  SerialFaults faults() const;
  const SimLineSensorConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helmcal::sim

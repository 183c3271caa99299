#pragma once
// The monitor magnetometer, simulated on a pseudo-terminal: a three-axis fluxgate that stays at
// its own place in the cage (it does not turn with the fixture) and watches the ambient field
// through the whole campaign. Modelled on a Bartington Mag-03 class fluxgate (Bartington
// Instruments, Mag-03 data sheet DS0013 and operation manual OM1004): a measuring range of
// +-100 uT per axis (the Mag-03MC100), scaling error within +-0.5 %, orthogonality within
// +-0.5 deg, a zero-field offset of a few nT, and a noise of a few pT/sqrt(Hz) at 1 Hz, far below
// the digitiser's 1 nT. Its analogue outputs are taken to be digitised by a small
// microcontroller that writes one line per sample in nT, `F,x,y,z*HH`, and answers the
// reference's line protocol (hardware/sim/line_commands: ID?, Q, STREAM, RATE). The lab reads it
// with the reference's driver (`monitor:` of the lab config, `tag: F`).
//
// It sees World::field_at_cage_point_ut at its place: E + d(t) + K_m I, where K_m is the coils'
// matrix at that place (Biot-Savart through coils.geometry), not the centre's.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "hardware/sim/serial_faults.hpp"
#include "hardware/sim/world.hpp"

namespace helmcal::sim {

struct SimMonitorConfig {
  // Where it stands, metres from the coil centre, coil frame. Absent: the lab's monitor.position_m.
  std::optional<Vec3> position_m;
  // Its own errors, each within the data sheet's bounds quoted above.
  Vec3 offset_ut{0.004, -0.003, 0.002};    // a few nT
  Vec3 scale_error{0.002, -0.003, 0.001};  // of 1 (+-0.5 %)
  // Non-orthogonality of its y axis towards x, and of z towards x and y (deg, +-0.5 deg).
  Vec3 orthogonality_deg{0.10, -0.15, 0.20};
  double range_ut = 100;                   // per axis; beyond it the output saturates
  double noise_ut = 0.001;                 // per axis, 1 sigma: the digitiser's
  double rate_hz = 10;
  std::uint64_t seed = 5;
  bool streaming = true;
  std::string link_path;                   // optional stable symlink to the slave
  SerialFaults faults;                     // overflow is ignored
};

// The `simulation.monitor:` section. Unknown keys are InputErrors.
SimMonitorConfig parse_sim_monitor_config(const YAML::Node& node, const std::string& file);

// The fluxgate's response: scale and non-orthogonality (the reading per true field, coil frame).
Mat3 monitor_response(const SimMonitorConfig& config);

// The noise-free reading (uT) of the monitor at its place: S f(p) + offset, saturated at range.
Vec3 monitor_reading_ut(const World& world, const SimMonitorConfig& config);

class SimMonitorDevice {
 public:
  // `config.position_m` must be set (SimulatedLab fills it from the lab's monitor section).
  SimMonitorDevice(World& world, SimMonitorConfig config);
  ~SimMonitorDevice();
  SimMonitorDevice(const SimMonitorDevice&) = delete;
  SimMonitorDevice& operator=(const SimMonitorDevice&) = delete;

  void start();
  void stop();
  std::string path() const;
  void set_faults(const SerialFaults& f);
  SerialFaults faults() const;
  const SimMonitorConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helmcal::sim

#pragma once
// The simulated lab assembled: one World behind a Modbus supply (one three-channel unit, or one
// Riden unit per axis and a relay board, each on its own link), one pseudo-terminal device per
// lab sensor (an HMC5883L bridge or an RM3100 line sensor), the reference
// and the simulation control, all built from a lab config's `simulation:` section
// (docs/simulation.md). Drivers reach it exactly as they reach a real lab, through lab_config().
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hardware/lab_config.hpp"
#include "hardware/sim/modbus_server.hpp"
#include "hardware/sim/per_axis_supply.hpp"
#include "hardware/sim/serial_faults.hpp"
#include "hardware/sim/sim_monitor.hpp"
#include "hardware/sim/sim_supply.hpp"
#include "hardware/sim/world.hpp"

namespace helmcal::sim {

struct Endpoints {
  std::string modbus;     // "127.0.0.1:PORT"; empty with topology: per_axis
  std::string modbus_rtu; // "/dev/pts/N" with simulation.supply_link: rtu, else empty
  // topology: per_axis: each link (x, y, z, relay) and where it is served ("127.0.0.1:PORT" or
  // "/dev/pts/N"); empty otherwise.
  std::map<std::string, std::string> modbus_links;
  std::string sensor;     // the primary sensor's pseudo-terminal (a stable symlink to it)
  std::map<std::string, std::string> sensors;  // every sensor's, by the lab's names (link_dir/NAME)
  std::string reference;  // pseudo-terminal (a stable symlink to it)
  std::string monitor;    // the monitor's, when the lab has one (a stable symlink to it); else empty
  std::string control;    // "tcp://127.0.0.1:PORT"
};

// Every check SimulatedLab's constructor makes on config.simulation (keys, types, the simulated
// supply's limit against supply.limits), starting nothing: for `helmcal validate` and `run`.
// Throws InputError naming file:line:col.
void check_simulated_lab(const hardware::LabConfig& config);

class SimulatedLab {
 public:
  // Reads config.simulation (keys in docs/simulation.md); throws InputError naming file:line:col.
  explicit SimulatedLab(const hardware::LabConfig& config);
  ~SimulatedLab();  // stops everything
  SimulatedLab(const SimulatedLab&) = delete;
  SimulatedLab& operator=(const SimulatedLab&) = delete;

  // Binds the loopback ports, opens the pseudo-terminals, starts the threads. Throws JobError /
  // HardwareError if a port cannot be bound.
  void start();
  // Idempotent. The supply's outputs go off first, so the coils end at zero.
  void stop();
  bool running() const;

  Endpoints endpoints() const;
  // `config` with the endpoints filled in and simulation_control set (valid after start()).
  hardware::LabConfig lab_config() const;
  // The same as YAML, for a second process to use as --config (without the `simulation:`
  // section: that process drives a running lab, it does not start one).
  void write_lab_config(const std::string& path) const;
  // {"modbus": "127.0.0.1:PORT", "sensor": "/...", "reference": "/...", "control": "tcp://..."},
  // plus "monitor": "/..." with a monitor, "modbus_rtu": "/dev/pts/N" when the supply is also served over RTU; with topology:
  // per_axis "modbus_links": {"x": ..., "y": ..., "z": ..., "relay": ...} instead of "modbus";
  // "sensors": {NAME: "/...", ...} unless the lab has only the one sensor named "sensor".
  void write_endpoints_json(const std::string& path) const;

  World& world();
  // The three-channel supply; throws JobError with topology: per_axis (use per_axis_supply()).
  SimSupply& supply();
  bool per_axis() const;
  PerAxisSupply& per_axis_supply();  // throws JobError unless topology: per_axis
  // Either topology's supply seen as three channels, and its polarity relays.
  SimSupplyState supply_state() const;
  SimRelayState relay_state() const;

  // On every link of the supply.
  void set_modbus_faults(const ModbusFaults& faults);
  ModbusFaults modbus_faults() const;
  void close_modbus_connections();
  ModbusServer::Stats modbus_stats() const;  // requests, dropped, late, exceptions, connections
  // The primary sensor (the first of the lab's sensors).
  void set_sensor_faults(const SerialFaults& faults);
  SerialFaults sensor_faults() const;
  // A sensor by the lab's name; JobError for a name the lab does not have.
  void set_sensor_faults(const std::string& name, const SerialFaults& faults);
  SerialFaults sensor_faults(const std::string& name) const;
  std::vector<std::string> sensor_names() const;  // the lab's order
  void set_reference_faults(const SerialFaults& faults);
  // The monitor (a lab with a monitor: section): its simulated config, position filled in.
  bool has_monitor() const;
  const SimMonitorConfig& monitor_config() const;  // throws JobError without a monitor
  SerialFaults reference_faults() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helmcal::sim

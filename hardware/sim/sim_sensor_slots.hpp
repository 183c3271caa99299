#pragma once
// The simulated devices behind a lab's sensors: `simulation.sensor:` (a lab with one sensor) or
// `simulation.sensors: {NAME: {...}}`, matched by name to the lab's `sensors:` (docs/simulation.md).
#include <string>
#include <vector>

#include "common/yaml_reader.hpp"
#include "hardware/lab_config.hpp"
#include "hardware/sim/sim_line_sensor.hpp"
#include "hardware/sim/sim_sensor.hpp"

namespace helmcal::sim {

// The simulated device behind one sensor of the lab: its kind is the lab's.
struct SimSensorSlot {
  std::string name;
  hardware::SensorKind kind = hardware::SensorKind::hmc5883l_bridge;
  std::string section;            // "simulation.sensor" or "simulation.sensors.NAME", for messages
  SimSensorConfig bridge;         // kind hmc5883l_bridge
  SimLineSensorConfig line;       // kind line
};

// One slot per lab sensor, in the lab's order. `simulation` is the `simulation:` section. Refuses
// at file:line an entry naming no lab sensor, a type other than its lab sensor's, `sensor:` for a
// lab of several, both forms at once, and a `type: line` lab sensor that could not read the
// simulated line sensor's lines. A lab sensor with no entry gets the defaults (its own seed).
std::vector<SimSensorSlot> parse_sensor_slots(const hardware::LabConfig& config, const yaml::Section& simulation);

// "adcs, boom"
std::string sensor_names_text(const hardware::LabConfig& config);

}  // namespace helmcal::sim

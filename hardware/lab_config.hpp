#pragma once
// A lab configuration file (config/*.yaml), parsed and checked before any hardware is touched.
// The full reference of every key is docs/lab-config.md.
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/coil_geometry.hpp"
#include "common/lab_defaults.hpp"
#include "hardware/lab_monitor.hpp"
#include "hardware/lab_sensors.hpp"
#include "hardware/modbus/supply_config.hpp"
#include "hardware/serial/magnetometer_config.hpp"
#include "hardware/units.hpp"

namespace helmcal::hardware {

struct CoilConfig {
  Mat3 matrix_ut_per_a = Mat3::Identity() * kDefaultCoilConstantUtPerA;  // nominal K: field at the centre per ampere
  double earth_field_max_ut = kDefaultEarthFieldMaxUt;  // largest ambient field the coils must cancel
  // The pairs' shapes, for the field away from the centre (calibration/coil_field); without it a
  // sensor off the centre is taken to see the centre field.
  std::optional<CoilGeometry> geometry;
};

// `helmcal hil` (docs/hil.md): how long a client may stay silent before the coils are ramped to
// zero and the server waits for the next client; and, with a monitor, how long after a set its
// samples are passed over for the ambient change (the coils' settling and the monitor's own
// reading time).
struct HilConfig {
  int client_timeout_ms = 500;
  // Four L/R of the simulated coils (5 ms): a step's field is then within 2 % of its end.
  int monitor_settle_ms = 20;
};

struct LabConfig {
  std::string name;
  std::string source_path;          // the file it was read from, for messages and the run folder
  CoilConfig coils;
  SupplyConfig supply;
  // The magnetometers under calibration, in the file's order; never empty. The first is the
  // primary: its calibration is the run's calibration.json, and playback reads it.
  std::vector<LabSensor> sensors{LabSensor{}};
  ReferenceConfig reference;        // the reference magnetometer at the centre
  HilConfig hil;
  // The monitor magnetometer at its own place in the cage, watching the ambient field; optional.
  std::optional<LabMonitor> monitor;
  // Set only for a simulated lab: where its simulation control listens (tcp://127.0.0.1:PORT).
  // The simulated operator turns the fixture through it.
  std::optional<std::string> simulation_control;
  YAML::Node simulation;            // the `simulation:` section, for hardware/sim; may be null
  // The whole document as read, so a simulated lab can write it back with its endpoints filled
  // in (SimulatedLab::write_lab_config). A YAML::Node shares its data: YAML::Clone before editing.
  YAML::Node document;

  const LabSensor& primary_sensor() const { return sensors.front(); }
  const LabSensor* find_sensor(const std::string& name) const;
};

// Throws InputError naming file:line:column for any unknown key, wrong type or missing value.
// `origin_path`: the config `path` is a copy of (a run folder's lab.yaml, resumed without
// --config): files it names relatively are looked for beside the origin first, then beside the copy.
LabConfig load_lab_config(const std::string& path, const std::string& origin_path = "");
LabConfig parse_lab_config(const YAML::Node& root, const std::string& source_path, const std::string& origin_path = "");

}  // namespace helmcal::hardware

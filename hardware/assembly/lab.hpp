#pragma once
// The instruments of one lab, built from its config, not yet connected.
#include <memory>
#include <string>
#include <vector>

#include "hardware/coil_supply.hpp"
#include "hardware/driver_log.hpp"
#include "hardware/fixture_control.hpp"
#include "hardware/lab_config.hpp"
#include "hardware/magnetometer.hpp"

namespace helmcal::hardware {

// A magnetometer under calibration, by its name in the lab config.
struct NamedMagnetometer {
  std::string name;
  std::unique_ptr<Magnetometer> device;
};

struct Lab {
  std::unique_ptr<CoilSupply> supply;
  std::vector<NamedMagnetometer> sensors;   // the lab config's order; the first is the primary
  std::unique_ptr<Magnetometer> reference;
  std::unique_ptr<Magnetometer> monitor;    // null unless the lab config has a monitor: section
  std::unique_ptr<FixtureControl> fixture;  // null unless the simulator supplies its operator

  Magnetometer& sensor() const { return *sensors.front().device; }
};

// The driver of one sensor section (the bridge, or a line-format magnetometer).
std::unique_ptr<Magnetometer> make_sensor_driver(const LabSensor& sensor);

// The drivers only; lab.fixture is null (see sim::make_lab_with_operator for a simulated lab).
// The drivers log to `log` (null: the default logger); a command with a run folder passes the
// campaign logger, so their warnings land in its campaign.log.
Lab make_lab(const LabConfig& config, hardware::DriverLog log = nullptr);

}  // namespace helmcal::hardware

#include "hardware/assembly/lab.hpp"

#include "hardware/modbus/modbus_coil_supply.hpp"
#include "hardware/serial/hmc5883l_bridge.hpp"
#include "hardware/serial/reference_magnetometer.hpp"

namespace helmcal::hardware {

std::unique_ptr<Magnetometer> make_sensor_driver(const LabSensor& sensor) {
  if (sensor.kind == SensorKind::line) {
    ReferenceConfig line = sensor.line;
    const bool one = sensor.name == kSingleSensorName;  // the one-sensor form, `sensor:`
    line.role = one ? "sensor" : "sensor " + sensor.name;
    line.section = one ? "sensor" : "sensors." + sensor.name;
    return std::make_unique<ReferenceMagnetometer>(line);
  }
  return std::make_unique<Hmc5883lBridge>(sensor.bridge);
}

Lab make_lab(const LabConfig& config, DriverLog log) {
  Lab lab;
  lab.supply = std::make_unique<ModbusCoilSupply>(config.supply, real_clock(), std::move(log));
  for (const LabSensor& sensor : config.sensors) lab.sensors.push_back({sensor.name, make_sensor_driver(sensor)});
  lab.reference = std::make_unique<ReferenceMagnetometer>(config.reference);
  // `use: reference`: lab.monitor stays null; the session lends the reference as the monitor.
  if (config.monitor && !config.monitor->is_reference) {
    lab.monitor = std::make_unique<ReferenceMagnetometer>(config.monitor->line);
  }
  // lab.fixture stays null: a real lab has a person, whom the sequencer asks. A simulated lab's
  // operator comes from the simulator (sim::make_lab_with_operator).
  return lab;
}

}  // namespace helmcal::hardware

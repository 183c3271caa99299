#include "hardware/lab.hpp"

#include "hardware/modbus/modbus_coil_supply.hpp"
#include "hardware/serial/hmc5883l_bridge.hpp"
#include "hardware/serial/reference_magnetometer.hpp"
#include "hardware/sim_control_client.hpp"

namespace helmcal::hardware {

Lab make_lab(const LabConfig& config) {
  Lab lab;
  lab.supply = std::make_unique<ModbusCoilSupply>(config.supply);
  lab.sensor = std::make_unique<Hmc5883lBridge>(config.sensor);
  lab.reference = std::make_unique<ReferenceMagnetometer>(config.reference);
  // A simulated lab has a simulated operator: the fixture turns through the simulation control.
  // A real lab has a person, whom the sequencer asks (lab.fixture stays null).
  if (config.simulation_control) lab.fixture = std::make_unique<SimControlClient>(*config.simulation_control);
  return lab;
}

}  // namespace helmcal::hardware

#include "hardware/assembly/lab_with_operator.hpp"

#include <memory>

#include "hardware/sim/sim_control_client.hpp"

namespace helmcal::sim {

hardware::Lab make_lab_with_operator(const hardware::LabConfig& config, hardware::DriverLog log) {
  hardware::Lab lab = hardware::make_lab(config, std::move(log));
  if (config.simulation_control) lab.fixture = std::make_unique<SimControlClient>(*config.simulation_control);
  return lab;
}

}  // namespace helmcal::sim

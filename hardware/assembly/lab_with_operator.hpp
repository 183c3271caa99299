#pragma once
// The instruments of a lab plus, when the config names a simulation control, the simulated
// operator that turns the fixture through it. The drivers (hardware::make_lab) know nothing of
// the simulator; whoever runs a campaign calls this instead, so that a simulated campaign turns
// by itself and a real one asks the person (lab.fixture null).
#include "hardware/assembly/lab.hpp"
#include "hardware/lab_config.hpp"

namespace helmcal::sim {

// `log` as hardware::make_lab takes it.
hardware::Lab make_lab_with_operator(const hardware::LabConfig& config, hardware::DriverLog log = nullptr);

}  // namespace helmcal::sim

#pragma once
// The mistakes a real bench makes that each section alone cannot see, checked when a lab config
// is read (so `validate`, `check` and `run` refuse them before any port is opened):
//   - a sensor rate the HMC5883L bridge refuses (only a simulated lab takes others);
//   - one serial port named by two instruments (supply links, sensor, reference).
// Each refusal is an InputError at the file:line:column of the key that repeats or is wrong.
#include <string>

#include <yaml-cpp/yaml.h>

#include "hardware/lab_config.hpp"

namespace helmcal::hardware {

// The output rates the chip has and the bridge's RATE command accepts, Hz (HMC5883L datasheet,
// Table 5, "Data Output Rates"; hardware/firmware/hmc5883l_bridge/hmc5883l_bridge.ino kRates).
inline constexpr double kBridgeRatesHz[] = {0.75, 1.5, 3.0, 7.5, 15.0, 30.0, 75.0};

// True for a config whose instruments are simulated (a `simulation:` section, or the
// simulation_control that `helmcal simulate --write-config` writes).
bool is_simulated_lab(const LabConfig& config);

// `root` is the whole document, for the location of the key a refusal names.
void check_bench(const LabConfig& config, const YAML::Node& root, const std::string& file);

}  // namespace helmcal::hardware

#pragma once
// The instruments of one lab, built from its config, not yet connected.
#include <memory>

#include "hardware/coil_supply.hpp"
#include "hardware/fixture_control.hpp"
#include "hardware/lab_config.hpp"
#include "hardware/magnetometer.hpp"

namespace helmcal::hardware {

struct Lab {
  std::unique_ptr<CoilSupply> supply;
  std::unique_ptr<Magnetometer> sensor;
  std::unique_ptr<Magnetometer> reference;
  std::unique_ptr<FixtureControl> fixture;  // null unless the simulator supplies its operator
};

// The drivers only; lab.fixture is null (see sim::make_lab_with_operator for a simulated lab).
Lab make_lab(const LabConfig& config);

}  // namespace helmcal::hardware

#pragma once
// The instruments of one lab, built from its config, not yet connected.
#include <memory>

#include "hardware/coil_supply.hpp"
#include "hardware/driver_log.hpp"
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
// The drivers log to `log` (null: the default logger); a command with a run folder passes the
// campaign logger, so their warnings land in its campaign.log.
Lab make_lab(const LabConfig& config, hardware::DriverLog log = nullptr);

}  // namespace helmcal::hardware

#pragma once
// Who handles things in the cage: turns the satellite in its fixture, and moves the reference
// magnetometer when the lab uses it as the monitor (docs/ambient.md). In a real lab it is a
// person; in a dry run it is the simulated operator, through the simulator's control channel
// (docs/simulation.md).
#include "hardware/orientation.hpp"
#include "hardware/units.hpp"

namespace helmcal::hardware {

class FixtureControl {
 public:
  virtual ~FixtureControl() = default;
  virtual void set_orientation(Orientation o) = 0;
  virtual Orientation orientation() = 0;
  // Puts the reference magnetometer at `position_coil_m` (metres from the coil centre, coil frame).
  virtual void place_reference(const Vec3& position_coil_m) = 0;
};

}  // namespace helmcal::hardware

#pragma once
// Who turns the satellite in its fixture. In a real lab it is a person; in a dry run it is the
// simulated operator, through the simulator's control channel (docs/simulation.md).
#include "hardware/orientation.hpp"

namespace helmcal::hardware {

class FixtureControl {
 public:
  virtual ~FixtureControl() = default;
  virtual void set_orientation(Orientation o) = 0;
  virtual Orientation orientation() = 0;
};

}  // namespace helmcal::hardware

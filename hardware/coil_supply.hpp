#pragma once
// The three-axis coil power supply, as the sequencer sees it.
//
// Lifecycle (as ros2_control's hardware components): configure() opens the link and checks the
// device answers; activate() turns the outputs on at zero current; deactivate() ramps to zero and
// turns the outputs off. deactivate() is the safe state and must be callable at any time, from
// any state, more than once. Limits are enforced here, whatever a caller asks.
#include <string>
#include <vector>

#include "hardware/units.hpp"

namespace helmcal::hardware {

struct SupplyLimits {
  double max_current_a = 0.0;         // per channel, absolute
  double max_slew_a_per_s = 0.0;      // coils are inductive: every change is ramped
  double readback_tolerance_a = 0.0;  // |readback - setpoint| allowed once settled
};

struct SupplyStatus {
  bool outputs_on = false;
  Vec3 setpoint_a = Vec3::Zero();     // what was last commanded (signed, coil frame)
  Vec3 readback_a = Vec3::Zero();     // what the device measures
  std::vector<std::string> faults;    // named fault bits that are set, e.g. "over-current trip"
};

class CoilSupply {
 public:
  CoilSupply() = default;
  CoilSupply(const CoilSupply&) = delete;
  CoilSupply& operator=(const CoilSupply&) = delete;
  virtual ~CoilSupply() = default;

  // "Modbus TCP 127.0.0.1:1502 unit 1" or similar: for messages and the report.
  virtual std::string describe() const = 0;
  virtual const SupplyLimits& limits() const = 0;

  virtual void configure() = 0;
  virtual void activate() = 0;
  virtual void deactivate() = 0;

  // Ramps all three channels to current_a (signed, A) at the slew limit and returns once the
  // readback is within tolerance. Throws LimitError before writing if a channel is over the limit,
  // HardwareError if the device fails or reports a fault.
  virtual void set_currents(const Vec3& current_a) = 0;
  virtual Vec3 read_currents() = 0;
  virtual SupplyStatus status() = 0;
};

}  // namespace helmcal::hardware

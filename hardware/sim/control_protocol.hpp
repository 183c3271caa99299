#pragma once
// What the simulation control's request lines mean (docs/simulation.md, "Control protocol").
// The interpreter works on a ControlTarget, so it is tested without sockets or a whole lab;
// SimulatedLab is the real target.
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hardware/orientation.hpp"
#include "hardware/sim/sim_control_client.hpp"
#include "hardware/units.hpp"

namespace helmcal::sim {

enum class SerialDevice { sensor, reference };

// The injected faults of one simulated serial instrument.
struct SerialFaultState {
  double garbage_probability = 0.0;  // a line replaced by noise, per line
  double partial_probability = 0.0;  // a line cut short, per line
  bool stalled = false;              // the device stops sending (the line stays open)
  bool unplugged = false;            // the device vanishes (the pty is closed)
  bool overflow = false;             // every axis reads the overflow mark (-4096)
};

// The injected faults of one link of a supply with one unit per link (topology: per_axis).
struct LinkFaultState {
  sim::SimModbusFaults modbus;
  bool unplugged = false;  // the unit answers nothing (over TCP its connections close too)
  // What the unit's register 0 says; 0 for the relay board (it has none). Set to 0 for a unit:
  // back to the configured model (simulation.supply.model_id).
  long model_id = 0;
};

class ControlTarget {
 public:
  virtual ~ControlTarget() = default;
  virtual void set_orientation(hardware::Orientation o) = 0;
  virtual hardware::Orientation orientation() const = 0;
  // Where the reference magnetometer stands, metres from the coil centre, coil frame (an operator
  // moves it, e.g. to a monitoring place). A target that cannot move it refuses.
  virtual void set_reference_position(const hardware::Vec3& /*position_coil_m*/) {
    throw std::runtime_error("this simulated lab cannot move its reference");
  }
  virtual hardware::Vec3 reference_position_m() const { return hardware::Vec3::Zero(); }
  virtual sim::SimSupplyState supply_state() const = 0;
  // A bipolar supply has no relays: the default.
  virtual sim::SimRelayState relay_state() const { return {}; }
  virtual hardware::Vec3 field_at_centre_ut() const = 0;
  virtual hardware::Vec3 field_in_sensor_frame_ut() const = 0;
  // The world's clock (s since it started) and its ambient change d(t) now (simulation.ambient;
  // zero without one), for the tests that set a run's record against the truth.
  virtual double elapsed_s() const { return 0.0; }
  virtual hardware::Vec3 ambient_change_ut() const { return hardware::Vec3::Zero(); }
  virtual void set_modbus_faults(const sim::SimModbusFaults& faults) = 0;
  virtual sim::SimModbusFaults modbus_faults() const = 0;
  virtual void close_modbus_connections() = 0;
  virtual void trip_supply(int fault_bit) = 0;
  virtual void set_serial_faults(SerialDevice device, const SerialFaultState& faults) = 0;
  virtual SerialFaultState serial_faults(SerialDevice device) const = 0;
  // The lab's sensors by name, for `fault sensor:NAME` (SerialDevice::sensor is the first). None:
  // the target has only the one sensor.
  virtual std::vector<std::string> sensor_names() const { return {}; }
  // Only for a name sensor_names() lists.
  virtual void set_named_sensor_faults(const std::string& /*name*/, const SerialFaultState& /*faults*/) {}
  virtual SerialFaultState named_sensor_faults(const std::string& /*name*/) const { return {}; }
  // The true field at a named sensor's position, fixture frame, before its mounting and errors
  // (World::field_in_sensor_frame_at_ut). Only for a name sensor_names() lists.
  virtual hardware::Vec3 field_at_sensor_ut(const std::string& /*name*/) const { return hardware::Vec3::Zero(); }
  // The links of a supply with one unit per link ("x", "y", "z", "relay"); none for one unit.
  virtual std::vector<std::string> supply_links() const { return {}; }
  // Only for a name supply_links() lists.
  virtual LinkFaultState link_faults(const std::string& /*link*/) const { return {}; }
  virtual void set_link_faults(const std::string& /*link*/, const LinkFaultState& /*faults*/) {}
};

// One request line -> one reply line, "ok ..." or "error ...". Never throws.
std::string handle_control_line(ControlTarget& target, std::string_view line);

// The reply fragments, shared with tests: "drop=0.1 late=0 late_ms=0 exception=0".
std::string describe(const sim::SimModbusFaults& f);
std::string describe(const SerialFaultState& f);

}  // namespace helmcal::sim

#pragma once
// The three-axis coil power supply, as the sequencer sees it.
//
// Lifecycle (as ros2_control's hardware components): configure() opens the link and checks the
// device answers; activate() turns the outputs on at zero current; deactivate() ramps to zero and
// turns the outputs off. deactivate() is the safe state and must be callable at any time, from
// any state, more than once. Limits are enforced here, whatever a caller asks.
#include <optional>
#include <string>
#include <vector>

#include "common/clock.hpp"
#include "hardware/units.hpp"

namespace helmcal::hardware {

struct SupplyLimits {
  double max_current_a = 0.0;         // per channel, absolute
  double max_slew_a_per_s = 0.0;      // coils are inductive: every change is ramped
  double readback_tolerance_a = 0.0;  // |readback - setpoint| allowed once settled
};

// What a command (CoilSupply::command_currents) did: the readback read once after the writes, and
// when the last setpoint write was answered, on the supply's injected clock (none when the supply
// cannot tell: the caller takes the moment the command returned).
struct CommandedCurrents {
  Vec3 read_a = Vec3::Zero();
  std::optional<Clock::SteadyTime> written;
};

struct SupplyStatus {
  bool outputs_on = false;
  Vec3 setpoint_a = Vec3::Zero();     // what was last commanded (signed, coil frame)
  Vec3 readback_a = Vec3::Zero();     // what the device measures
  std::vector<std::string> faults;    // named fault bits that are set, e.g. "over-current trip"
};

// What answers where one supply channel's unit should be (`helmcal identify`): read from the
// registers the map documents (model id; serial number and firmware where documented), nothing
// written.
struct UnitIdentity {
  std::string channel;           // "x"
  std::string link;              // "Modbus RTU /dev/serial/by-path/... 115200 8N1"
  int unit_id = 0;
  std::string model_name;        // what the register means: "model id"
  long model_id = -1;            // -1: not read
  bool model_accepted = false;
  std::string model_expected;    // "60060-60064"
  std::string serial_number;     // empty: not documented by the map, or not read
  std::string firmware;          // "1.28"; empty: not documented, or not read
  std::string expect_serial;     // the lab config's identify.<channel>.serial_number, if any
  std::string error;             // why the unit could not be read; empty when it answered
};

// A polarity relay, for the click test at rest (`helmcal relays`).
struct RelayAtRest {
  int index = 0;          // the channel: 0 x, 1 y, 2 z
  std::string channel;    // "x"
  std::string where;      // "coil 0 of unit 1 on Modbus RTU /dev/... 9600 8N1"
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
  // The readback with which the last set_currents came within tolerance (the coils settled, the
  // status read with it), without a request of its own: what a sweep records beside a point
  // sampled right after the change. A supply that keeps none reads the readback now.
  virtual Vec3 settled_currents() { return read_currents(); }
  // For a stream of small changes, one each period (hardware in the loop): writes the setpoints
  // at the slew limit and returns the readback and the statuses read once right after the writes,
  // without polling until the coils settle (their L/R does that within the period; the next call's
  // read sees it). A fault the statuses show throws as set_currents does. A change that reverses a
  // polarity relay takes set_currents' whole path. A supply that has no such path settles.
  virtual CommandedCurrents command_currents(const Vec3& current_a) {
    set_currents(current_a);
    return {settled_currents(), std::nullopt};
  }
  virtual SupplyStatus status() = 0;
  // Per channel with an identify register, what answers on its link (connects if need be; writes
  // nothing). A supply with no identify registers has nothing to say.
  virtual std::vector<UnitIdentity> identify_units() { return {}; }
  // The channels with a polarity relay, and one of them set while the supply is not active and
  // that channel carries no current with its output off (after configure()). Throws LimitError,
  // before writing, when the channel is not at rest. A supply without relays has none.
  virtual std::vector<RelayAtRest> polarity_relays() { return {}; }
  virtual void set_relay_at_rest(int channel, bool reversed);
};

inline void CoilSupply::set_relay_at_rest(int, bool) {}

}  // namespace helmcal::hardware

#pragma once
// A client of the simulated lab's control channel (docs/simulation.md): the simulated operator
// that turns the fixture, and the hand that injects faults and reads the simulated supply's
// true state. Works from any process that knows the endpoint ("tcp://127.0.0.1:PORT"), so the
// fault tests can drive a `helmcal simulate` running elsewhere. Lives with the simulator
// (helmcal_sim): the drivers carry no fault-injection API.
#include <array>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "hardware/fixture_control.hpp"
#include "hardware/orientation.hpp"
#include "hardware/units.hpp"

namespace helmcal::sim {

using hardware::Vec3;

// The simulated supply as the simulator knows it (not as the Modbus driver reads it).
struct SimSupplyState {
  bool outputs_on = false;
  Vec3 setpoint_a = Vec3::Zero();
  Vec3 output_a = Vec3::Zero();   // what the supply drives now (after slew)
  std::uint16_t status_bits = 0;  // bit 0 over-current trip, 1 over-temperature, 2 interlock, 3 watchdog
};

// The simulated supply's polarity relays (simulation.supply.polarity: relays), as the simulator
// recorded them: every change of state and those made with current flowing.
struct SimRelayState {
  bool present = false;  // false: a bipolar supply without relays
  std::array<bool, 3> reversed{false, false, false};
  int switches = 0;
  int under_current = 0;
};

// Probabilities per request, 0..1.
struct SimModbusFaults {
  double drop_probability = 0.0;
  double late_probability = 0.0;
  int late_ms = 0;
  double exception_probability = 0.0;
};

// Fields left empty are not changed.
struct SimSerialFaults {
  std::optional<double> garbage_probability;
  std::optional<double> partial_probability;
  std::optional<bool> stalled;
  std::optional<bool> unplugged;
  std::optional<bool> overflow;
};

class SimControlClient final : public hardware::FixtureControl {
 public:
  explicit SimControlClient(std::string endpoint,
                            std::chrono::milliseconds timeout = std::chrono::milliseconds(2000));
  ~SimControlClient() override;
  SimControlClient(const SimControlClient&) = delete;
  SimControlClient& operator=(const SimControlClient&) = delete;

  const std::string& endpoint() const { return endpoint_; }

  // FixtureControl
  void set_orientation(hardware::Orientation o) override;
  hardware::Orientation orientation() override;
  void place_reference(const Vec3& position_coil_m) override { set_reference_position(position_coil_m); }

  // The simulated operator moves the reference magnetometer (metres from the coil centre, coil
  // frame); it then reads the field there. And where it stands now.
  void set_reference_position(const Vec3& position_coil_m);
  Vec3 reference_position_m();

  SimSupplyState supply_state();
  SimRelayState relay_state();
  // The true field at the coil centre (coil frame) and in the sensor frame, uT.
  std::pair<Vec3, Vec3> field_ut();
  // The true field at the lab's sensor `name`, where it is, in the fixture frame (before its
  // mounting and its errors), uT.
  Vec3 field_at_sensor_ut(const std::string& name);
  // The world's clock (s since it started) and its ambient change d(t) now, coil frame, uT.
  std::pair<double, Vec3> ambient();
  void set_modbus_faults(const SimModbusFaults& faults);
  void close_modbus_connections();
  void trip_supply(int fault_bit);
  // device: "sensor" (the primary), "sensor:NAME" (a sensor by the lab's name) or "reference"
  void set_serial_faults(const std::string& device, const SimSerialFaults& faults);
  // The same, for the lab's sensor `name`.
  void set_sensor_faults(const std::string& name, const SimSerialFaults& faults);
  void clear_faults();

  // Sends one request line; returns the text after "ok " or throws HardwareError with the
  // simulator's "error ..." reason, or if the simulator does not answer within the timeout.
  std::string command(const std::string& line);

 private:
  void connect_locked();
  void disconnect_locked();
  std::string exchange_locked(const std::string& line);

  std::string endpoint_;
  std::string host_;
  int port_ = 0;
  std::chrono::milliseconds timeout_;
  std::mutex mutex_;
  int fd_ = -1;
  std::string pending_;  // bytes received after the last reply line
};

}  // namespace helmcal::sim

#pragma once
// The coil supply driver's requests replayed on a clock of the model's own, for the campaign-time
// prediction and the playback pace check. It makes the requests CoilSupply::set_currents makes
// (hardware/modbus/modbus_coil_supply.cpp) in the same order, each link waiting its interval after
// its previous request began (ModbusLink::pace), and counts them per link. Pure: no real time.
#include <array>
#include <set>
#include <vector>

#include "hardware/units.hpp"
#include "sequencer/supply_figures.hpp"

namespace helmcal::sequencer {

using hardware::Vec3;

// What a request is for, as the driver makes it (docs/modbus.md, "Requests per point").
enum class RequestKind { status, setpoint, readback, enable, relay };
inline constexpr std::size_t kRequestKinds = 5;
const char* to_string(RequestKind kind);

class SupplyModel {
 public:
  explicit SupplyModel(const SupplyFigures& f);

  double now_s() const { return t_s_; }
  void wait(double s) { t_s_ += s; }
  void wait_until(double t_s) { t_s_ = t_s > t_s_ ? t_s : t_s_; }

  void request(int link, RequestKind kind);

  // CoilSupply::set_currents: faults; for a channel whose polarity relay must change, the ramp
  // to zero of it and of the channels sharing its output enable, the readback polled down, the
  // outputs off, the relay, the outputs on; the ramp, readback polled until within tolerance (for
  // supply.readback_settle_ms after the last write: the lab config's figure for the supply's own
  // slew and the coils' L/R), faults again.
  void set_currents(const Vec3& to_a);
  void read_currents() { read_currents({0, 1, 2}); }

  // Requests made so far, per link (the index of SupplyFigures::link_min_interval_s).
  const std::vector<long>& requests() const { return requests_; }
  // Requests made so far, per kind (index: RequestKind).
  const std::array<long, kRequestKinds>& requests_by_kind() const { return by_kind_; }
  // Polarity relay changes made so far.
  long flips() const { return flips_; }

 private:
  void read_currents(const std::set<int>& channels);
  void settle(const std::set<int>& channels, bool moved);
  void switch_outputs(const std::set<int>& channels);
  void read_status();
  bool ramp(const Vec3& to_a);

  const SupplyFigures& f_;
  std::vector<double> last_start_s_;
  std::vector<long> requests_;
  std::array<long, kRequestKinds> by_kind_{};
  long flips_ = 0;
  double t_s_ = 0;
  Vec3 setpoint_a_ = Vec3::Zero();
  std::array<int, 3> sign_{1, 1, 1};  // each polarity relay's direction; at rest after activation
};

}  // namespace helmcal::sequencer

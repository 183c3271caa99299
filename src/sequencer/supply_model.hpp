#pragma once
// The coil supply driver's requests replayed on a clock of the model's own, for the campaign-time
// prediction and the playback pace check. It makes the requests CoilSupply::set_currents makes
// (hardware/modbus/modbus_coil_supply.cpp) in the same order, each link waiting its interval after
// its previous request began (ModbusLink::pace), the links of one step at once (the driver's
// LinkJobs: one strand per link), and counts them per link. Pure: no real time.
#include <array>
#include <utility>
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

  void request(int link, RequestKind kind) { batch({{link, kind}}); }
  // Requests that go out at once, each link's in the order given on its own strand: the clock
  // moves to the end of the slowest link's last one.
  void batch(const std::vector<std::pair<int, RequestKind>>& requests);

  // CoilSupply::set_currents: for a channel whose polarity relay must change, the ramp to zero of
  // it and of the channels sharing its output enable, the readback polled down, the outputs off,
  // the readback polled to zero, the relay, the statuses not polled, the outputs on; the ramp, the
  // readback polled until within tolerance (for supply.readback_settle_ms after the last write:
  // the lab config's figure for the supply's own slew and the coils' L/R), the statuses no
  // readback block holds.
  // Activates first when the outputs are off (as the engine does before a change).
  void set_currents(const Vec3& to_a);
  // CoilSupply::command_currents: the ramp, one poll of the readback blocks and the statuses no
  // block holds; set_currents' whole path when a polarity relay must change or the outputs are off.
  void command_currents(const Vec3& to_a);
  void read_currents() { read_currents({0, 1, 2}); }
  // CoilSupply::activate: every status, the readbacks, the setpoints written to zero, the outputs
  // off, the readback polled at zero, the polarity relays reset to normal, the outputs on, every
  // status again. deactivate: the ramp to zero and the outputs off (the engine, at a prompt).
  void activate();
  void deactivate();

  // Requests made so far, per link (the index of SupplyFigures::link_min_interval_s).
  const std::vector<long>& requests() const { return requests_; }
  // Requests made so far, per kind (index: RequestKind).
  const std::array<long, kRequestKinds>& requests_by_kind() const { return by_kind_; }
  // Polarity relay changes made so far.
  long flips() const { return flips_; }

 private:
  // One poll: the readback blocks holding a channel of `channels`, all at once; returns them.
  std::set<std::size_t> read_currents(const std::set<int>& channels);
  // Polls `channels` (for readback_settle_s after the ramp when it `moved`); returns the blocks.
  std::set<std::size_t> settle(const std::set<int>& channels, bool moved);
  void switch_outputs(const std::set<int>& channels);
  // The status registers the poll of `polled` blocks has not read: those read on their own and
  // those of the other blocks.
  void read_status(const std::set<std::size_t>& polled);
  void read_every_status();
  bool ramp(const Vec3& to_a);

  const SupplyFigures& f_;
  std::vector<double> last_start_s_;
  std::vector<long> requests_;
  std::array<long, kRequestKinds> by_kind_{};
  long flips_ = 0;
  double t_s_ = 0;
  Vec3 setpoint_a_ = Vec3::Zero();
  std::array<bool, 3> has_relay() const {
    return {f_.polarity_link[0] >= 0, f_.polarity_link[1] >= 0, f_.polarity_link[2] >= 0};
  }
  std::array<int, 3> sign_{1, 1, 1};  // each polarity relay's direction; at rest after activation
  bool active_ = false;
  // The readback blocks of the figures, or one per channel on its channel_link when there are none.
  std::vector<SupplyFigures::ReadBlock> blocks_;
};

}  // namespace helmcal::sequencer

#include "sequencer/supply_model.hpp"

#include "hardware/polarity.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace helmcal::sequencer {

SupplyModel::SupplyModel(const SupplyFigures& f)
    : f_(f), last_start_s_(std::max<std::size_t>(1, f.link_min_interval_s.size()), -1e9),
      requests_(last_start_s_.size(), 0), blocks_(f.readback_blocks) {
  if (blocks_.empty()) {
    for (std::size_t i = 0; i < 3; ++i) {
      SupplyFigures::ReadBlock b;
      b.link = f.channel_link[i];
      b.channels[i] = true;
      blocks_.push_back(b);
    }
  }
}

const char* to_string(RequestKind kind) {
  switch (kind) {
    case RequestKind::status: return "status";
    case RequestKind::setpoint: return "setpoint";
    case RequestKind::readback: return "readback";
    case RequestKind::enable: return "enable";
    case RequestKind::relay: return "relay";
  }
  return "?";
}

void SupplyModel::batch(const std::vector<std::pair<int, RequestKind>>& requests) {
  const double begin_s = t_s_;
  double end_s = begin_s;
  std::map<std::size_t, double> strand_s;  // each link's own time within the batch
  for (const auto& [link, kind] : requests) {
    ++by_kind_[static_cast<std::size_t>(kind)];
    const std::size_t l = link >= 0 && static_cast<std::size_t>(link) < last_start_s_.size() ? static_cast<std::size_t>(link) : 0;
    const double interval_s = l < f_.link_min_interval_s.size() ? f_.link_min_interval_s[l] : 0.0;
    double& t = strand_s.try_emplace(l, begin_s).first->second;
    const double start = std::max(t, last_start_s_[l] + interval_s);
    last_start_s_[l] = start;
    ++requests_[l];
    t = start + f_.request_s;
    end_s = std::max(end_s, t);
  }
  t_s_ = end_s;
}

void SupplyModel::activate() {
  read_every_status();
  read_currents({0, 1, 2});
  ramp(Vec3::Zero());
  std::vector<std::pair<int, RequestKind>> zero;
  for (std::size_t i = 0; i < 3; ++i) zero.push_back({f_.channel_link[i], RequestKind::setpoint});
  batch(zero);
  switch_outputs({0, 1, 2});
  read_currents({0, 1, 2});
  std::set<int> relayed;
  for (int i = 0; i < 3; ++i) {
    if (f_.polarity_link[static_cast<std::size_t>(i)] >= 0) relayed.insert(i);
  }
  if (!relayed.empty()) {
    read_currents(relayed);
    for (int i : relayed) request(f_.polarity_link[static_cast<std::size_t>(i)], RequestKind::relay);
  }
  sign_ = {1, 1, 1};
  switch_outputs({0, 1, 2});
  read_every_status();
  active_ = true;
}

void SupplyModel::deactivate() {
  ramp(Vec3::Zero());
  switch_outputs({0, 1, 2});
  active_ = false;
}

void SupplyModel::set_currents(const Vec3& to_a) {
  if (!active_) activate();
  const std::set<int> flip = hardware::reversing_channels(has_relay(), sign_, to_a);
  if (!flip.empty()) {
    std::set<int> zeroed;
    for (int i = 0; i < 3; ++i)
      for (int f : flip)
        if (f_.enable_group[static_cast<std::size_t>(i)] == f_.enable_group[static_cast<std::size_t>(f)]) zeroed.insert(i);
    Vec3 mid = to_a;
    for (int i : zeroed) mid(i) = 0;
    settle(zeroed, ramp(mid));
    switch_outputs(zeroed);
    // With the output off the coil decays at its L/R: one poll sees it under half the tolerance.
    read_currents(flip);
    std::vector<std::pair<int, RequestKind>> relays;
    for (int i : flip) {
      relays.push_back({f_.polarity_link[static_cast<std::size_t>(i)], RequestKind::relay});
      sign_[static_cast<std::size_t>(i)] = to_a(i) > 0 ? 1 : -1;
      ++flips_;
    }
    batch(relays);
    // The driver reads the statuses of the channels going on again that no poll has just read:
    // those read on their own (the blocks of a channel hold its own status where there are any).
    std::vector<std::pair<int, RequestKind>> statuses;
    for (int link : f_.status_links) statuses.push_back({link, RequestKind::status});
    batch(statuses);
    switch_outputs(zeroed);
  }
  read_status(settle({0, 1, 2}, ramp(to_a)));
}

void SupplyModel::command_currents(const Vec3& to_a) {
  if (!active_ || !hardware::reversing_channels(has_relay(), sign_, to_a).empty()) {
    set_currents(to_a);
    return;
  }
  ramp(to_a);
  read_status(read_currents({0, 1, 2}));
}

std::set<std::size_t> SupplyModel::read_currents(const std::set<int>& channels) {
  std::set<std::size_t> polled;
  std::vector<std::pair<int, RequestKind>> reads;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    bool wanted = false;
    for (int i : channels) wanted = wanted || blocks_[b].channels[static_cast<std::size_t>(i)];
    if (!wanted) continue;
    polled.insert(b);
    reads.push_back({blocks_[b].link, RequestKind::readback});
  }
  batch(reads);
  return polled;
}

std::set<std::size_t> SupplyModel::settle(const std::set<int>& channels, bool moved) {
  const double last_write_s = t_s_;
  std::set<std::size_t> polled = read_currents(channels);
  while (moved && t_s_ - last_write_s < f_.readback_settle_s) {
    wait(f_.poll_interval_s);
    polled = read_currents(channels);
  }
  return polled;
}

// One write per output enable among `channels` (off or on: the same cost), all at once.
void SupplyModel::switch_outputs(const std::set<int>& channels) {
  std::set<int> done;
  std::vector<std::pair<int, RequestKind>> writes;
  for (int i : channels) {
    const std::size_t c = static_cast<std::size_t>(i);
    if (done.insert(f_.enable_group[c]).second) writes.push_back({f_.enable_link[c], RequestKind::enable});
  }
  batch(writes);
}

// Each link's at once (the driver's read_faults).
void SupplyModel::read_status(const std::set<std::size_t>& polled) {
  std::vector<std::pair<int, RequestKind>> reads;
  for (int link : f_.status_links) reads.push_back({link, RequestKind::status});
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    if (polled.count(b)) continue;
    for (int k = 0; k < blocks_[b].statuses; ++k) reads.push_back({blocks_[b].link, RequestKind::status});
  }
  batch(reads);
}

void SupplyModel::read_every_status() { read_status({}); }

// The same stepping as the driver's ramp(): each step goes as far as the elapsed time allows, a
// step at least the slowest changing setpoint's link interval, each step's writes all at once.
bool SupplyModel::ramp(const Vec3& to_a) {
  const Vec3 from = setpoint_a_;
  const double span_a = (to_a - from).cwiseAbs().maxCoeff();
  if (span_a == 0) return false;
  double step_s = f_.ramp_step_s;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::size_t l = static_cast<std::size_t>(f_.channel_link[i]);
    if (to_a(static_cast<int>(i)) != from(static_cast<int>(i)) && l < f_.link_min_interval_s.size()) {
      step_s = std::max(step_s, f_.link_min_interval_s[l]);
    }
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(span_a / (f_.max_slew_a_per_s * step_s) - 1e-9)));
  const double start = t_s_;
  int k = 0;
  while (k < steps) {
    k = std::clamp(static_cast<int>(std::floor((t_s_ - start) / step_s + 1e-9)) + 1, k + 1, steps);
    const Vec3 s = k == steps ? to_a : Vec3(from + (to_a - from) * (static_cast<double>(k) / steps));
    std::vector<std::pair<int, RequestKind>> writes;
    for (int i = 0; i < 3; ++i) {
      if (s(i) != setpoint_a_(i)) {
        writes.push_back({f_.channel_link[static_cast<std::size_t>(i)], RequestKind::setpoint});
        setpoint_a_(i) = s(i);
      }
    }
    batch(writes);
    if (k < steps) wait(step_s);
  }
  return true;
}

}  // namespace helmcal::sequencer

#include "sequencer/supply_model.hpp"

#include <algorithm>
#include <cmath>

namespace helmcal::sequencer {

SupplyModel::SupplyModel(const SupplyFigures& f)
    : f_(f), last_start_s_(std::max<std::size_t>(1, f.link_min_interval_s.size()), -1e9),
      requests_(last_start_s_.size(), 0) {}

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

void SupplyModel::request(int link, RequestKind kind) {
  ++by_kind_[static_cast<std::size_t>(kind)];
  const std::size_t l = link >= 0 && static_cast<std::size_t>(link) < f_.link_min_interval_s.size()
                            ? static_cast<std::size_t>(link)
                            : 0;
  const double interval_s = l < f_.link_min_interval_s.size() ? f_.link_min_interval_s[l] : 0.0;
  const double start = std::max(t_s_, last_start_s_[l] + interval_s);
  last_start_s_[l] = start;
  ++requests_[l];
  t_s_ = start + f_.request_s;
}

void SupplyModel::set_currents(const Vec3& to_a) {
  read_status();
  std::set<int> flip;
  for (int i = 0; i < 3; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    if (f_.polarity_link[c] >= 0 && to_a(i) != 0 && (to_a(i) > 0 ? 1 : -1) != sign_[c]) flip.insert(i);
  }
  if (!flip.empty()) {
    std::set<int> zeroed;
    for (int i = 0; i < 3; ++i)
      for (int f : flip)
        if (f_.enable_group[static_cast<std::size_t>(i)] == f_.enable_group[static_cast<std::size_t>(f)]) zeroed.insert(i);
    Vec3 mid = to_a;
    for (int i : zeroed) mid(i) = 0;
    settle(zeroed, ramp(mid));
    switch_outputs(zeroed);
    for (int i : flip) {
      request(f_.polarity_link[static_cast<std::size_t>(i)], RequestKind::relay);
      sign_[static_cast<std::size_t>(i)] = to_a(i) > 0 ? 1 : -1;
      ++flips_;
    }
    switch_outputs(zeroed);
  }
  settle({0, 1, 2}, ramp(to_a));
  read_status();
}

void SupplyModel::read_currents(const std::set<int>& channels) {
  for (int i : channels) request(f_.channel_link[static_cast<std::size_t>(i)], RequestKind::readback);
}

void SupplyModel::settle(const std::set<int>& channels, bool moved) {
  const double last_write_s = t_s_;
  read_currents(channels);
  while (moved && t_s_ - last_write_s < f_.readback_settle_s) {
    wait(f_.poll_interval_s);
    read_currents(channels);
  }
}

// One write per output enable among `channels` (off or on: the same cost).
void SupplyModel::switch_outputs(const std::set<int>& channels) {
  std::set<int> done;
  for (int i : channels) {
    const std::size_t c = static_cast<std::size_t>(i);
    if (done.insert(f_.enable_group[c]).second) request(f_.enable_link[c], RequestKind::enable);
  }
}

void SupplyModel::read_status() {
  for (int link : f_.status_links) request(link, RequestKind::status);
}

// The same stepping as the driver's ramp(): each step goes as far as the elapsed time allows.
bool SupplyModel::ramp(const Vec3& to_a) {
  const Vec3 from = setpoint_a_;
  const double span_a = (to_a - from).cwiseAbs().maxCoeff();
  if (span_a == 0) return false;
  const double step_s = f_.ramp_step_s;
  const int steps = std::max(1, static_cast<int>(std::ceil(span_a / (f_.max_slew_a_per_s * step_s) - 1e-9)));
  const double start = t_s_;
  int k = 0;
  while (k < steps) {
    k = std::clamp(static_cast<int>(std::floor((t_s_ - start) / step_s + 1e-9)) + 1, k + 1, steps);
    const Vec3 s = k == steps ? to_a : Vec3(from + (to_a - from) * (static_cast<double>(k) / steps));
    for (int i = 0; i < 3; ++i) {
      if (s(i) != setpoint_a_(i)) {
        request(f_.channel_link[static_cast<std::size_t>(i)], RequestKind::setpoint);
        setpoint_a_(i) = s(i);
      }
    }
    if (k < steps) wait(step_s);
  }
  return true;
}

}  // namespace helmcal::sequencer

#pragma once
// What the campaign-time model and the playback pace check know of the coil supply: its slew
// limit, ramp step and readback polling, and where each request of the driver goes (which link,
// at what pace). Filled from the lab config by app/run_inputs.cpp (campaign_figures).
#include <array>
#include <string>
#include <vector>

namespace helmcal::sequencer {

struct SupplyFigures {
  double max_slew_a_per_s = 5.0;
  double ramp_step_s = 0.020;
  double poll_interval_s = 0.010;
  double readback_settle_s = 0.0;  // supply.readback_settle_ms: polls go on this long after the ramp
  // The link (index into link_min_interval_s) of each channel's setpoint and readback.
  std::array<int, 3> channel_link{0, 0, 0};
  // Per link: 1 / max_requests_per_s, 0 when unlimited.
  std::vector<double> link_min_interval_s{0.0};
  // Per link: the key of its pace in the lab config ("supply.links.x.max_requests_per_s"), for
  // messages. May be shorter than link_min_interval_s (then "supply.link.max_requests_per_s").
  std::vector<std::string> link_keys;
  // One entry per distinct status register read on its own, not in a readback block (after every
  // change, and before outputs go on again after a polarity flip): its link.
  std::vector<int> status_links;
  // The reads of one poll of the readbacks (hardware/modbus/read_plan.hpp): per block its link and
  // the channels whose readback it holds. Empty: one read per channel on its channel_link.
  struct ReadBlock {
    int link = 0;
    std::array<bool, 3> channels{};
    int statuses = 0;  // status registers it holds (read with the readbacks)
  };
  std::vector<ReadBlock> readback_blocks;
  // Unipolar channels reversed by polarity relays: per channel the link of its relay (-1: none),
  // the link of its output enable, and which enable it is (channels with the same number share
  // one register, and a flip of one zeroes them all, as the driver does).
  std::array<int, 3> polarity_link{-1, -1, -1};
  std::array<int, 3> enable_link{0, 0, 0};
  std::array<int, 3> enable_group{0, 1, 2};
  // One request's round trip on a link that answers at once (Modbus TCP on loopback: well under
  // a millisecond); a paced link's interval dominates it.
  double request_s = 0.0005;

  std::string link_key(std::size_t link) const {
    return link < link_keys.size() ? link_keys[link] : std::string("supply.link.max_requests_per_s");
  }
};

}  // namespace helmcal::sequencer

#pragma once
// Which reads make one poll of the readbacks: per block of registers, the channels whose readback
// and the status registers it holds. With supply.block_reads, the readbacks and statuses on one
// link, unit and table that lie within kMaxBlockWords of each other are one request (a Riden's
// I-OUT at 11 and protection at 16: holding 11..16); without it, each readback is its own read
// and every status is read on its own. The driver polls by this plan and the campaign-time model
// counts by it (app/run_inputs.cpp), so both make the same requests.
#include <array>
#include <vector>

#include "hardware/modbus/supply_config.hpp"

namespace helmcal::hardware {

// The widest block read: 16 registers are 32 bytes more on the wire than one register, under
// 3 ms at 115200 baud, against the request a second read would cost at a paced device's rate.
inline constexpr int kMaxBlockWords = 16;

struct ReadBlock {
  RegisterRef start;                       // link, unit, table and first address (resolved)
  int count = 0;                           // registers from start.address
  std::vector<int> readbacks;              // channels whose readback lies in it
  std::vector<int> statuses;               // channels whose status register lies in it (each register once)
};

struct ReadPlan {
  std::vector<ReadBlock> blocks;           // every channel's readback lies in exactly one
  std::vector<int> separate_statuses;      // channels whose status register is in no block (each register once)
  // The block holding channel i's readback.
  std::array<int, 3> block_of{0, 0, 0};
};

// `config` must be resolved (resolve_registers).
ReadPlan read_plan(const SupplyConfig& config);

}  // namespace helmcal::hardware

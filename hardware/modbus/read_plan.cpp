#include "hardware/modbus/read_plan.hpp"

#include <algorithm>
#include <set>
#include <tuple>

#include "hardware/modbus/register_codec.hpp"

namespace helmcal::hardware {

namespace {

// One register (or register pair) to read: a channel's readback or status.
struct Wanted {
  RegisterRef ref;
  int count = 1;
  int channel = 0;
  bool status = false;
};

using Group = std::tuple<std::string, int, RegisterTable>;  // link, unit, table: what one read can span

Group group_of(const RegisterRef& r) { return {r.link, r.unit_id, r.table}; }

}  // namespace

ReadPlan read_plan(const SupplyConfig& config) {
  std::vector<Wanted> wanted;
  std::set<std::tuple<std::string, int, RegisterTable, int>> statuses;  // each status register once
  for (int i = 0; i < 3; ++i) {
    const auto& ch = config.channels[static_cast<std::size_t>(i)];
    wanted.push_back({ch.readback.ref, register_count(ch.readback.type), i, false});
    if (ch.status && statuses.insert({ch.status->ref.link, ch.status->ref.unit_id, ch.status->ref.table,
                                      ch.status->ref.address}).second) {
      wanted.push_back({ch.status->ref, 1, i, true});
    }
  }
  // In address order within each group, so that a block grows from its lowest register.
  std::stable_sort(wanted.begin(), wanted.end(), [](const Wanted& a, const Wanted& b) {
    return std::tie(a.ref.link, a.ref.unit_id, a.ref.table, a.ref.address) <
           std::tie(b.ref.link, b.ref.unit_id, b.ref.table, b.ref.address);
  });
  ReadPlan plan;
  std::vector<ReadBlock> blocks;
  for (const Wanted& w : wanted) {
    ReadBlock* into = nullptr;
    if (config.block_reads && !blocks.empty()) {
      ReadBlock& last = blocks.back();
      const int end = std::max(last.start.address + last.count, w.ref.address + w.count);
      if (group_of(last.start) == group_of(w.ref) && end - last.start.address <= kMaxBlockWords) {
        last.count = end - last.start.address;
        into = &last;
      }
    }
    if (!into) {
      blocks.push_back({w.ref, w.count, {}, {}});
      into = &blocks.back();
    }
    (w.status ? into->statuses : into->readbacks).push_back(w.channel);
  }
  // A block with no readback is a status read on its own; the others are the poll.
  for (ReadBlock& b : blocks) {
    if (b.readbacks.empty()) {
      plan.separate_statuses.insert(plan.separate_statuses.end(), b.statuses.begin(), b.statuses.end());
      continue;
    }
    for (int i : b.readbacks) plan.block_of[static_cast<std::size_t>(i)] = static_cast<int>(plan.blocks.size());
    plan.blocks.push_back(std::move(b));
  }
  return plan;
}

}  // namespace helmcal::hardware

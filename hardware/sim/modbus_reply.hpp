#pragma once
// How the simulated supply answers one Modbus request, whatever carries it (TCP or RTU): the
// unit check, the refusals a real device makes, writes applied before the reply.
#include <cstdint>

#include "hardware/sim/sim_supply.hpp"

struct _modbus;
struct _modbus_mapping_t;

namespace helmcal::sim {

// `query` and `length` as modbus_receive returned them on `ctx`; `mapping` is the server's
// register bank (holding and input sized for SimSupply), refreshed from `supply` before replying.
void answer_request(_modbus* ctx, const std::uint8_t* query, int length, SimSupply& supply, _modbus_mapping_t* mapping);

}  // namespace helmcal::sim

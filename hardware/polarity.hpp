#pragma once
// Which channels must reverse their polarity relay before they can carry a current: asked by the
// Modbus driver, which switches the relays (at zero current, with the output off), and by the
// campaign's model of the supply (sequencer/supply_model), which predicts what that costs. One
// rule for both, so the prediction counts the reversals the driver makes.
#include <array>
#include <set>

#include "hardware/units.hpp"

namespace helmcal::hardware {

// The channels with a relay whose target is not zero and of the other sign than the relay's
// direction (+1 forward, -1 reversed). A zero target needs no reversal: it flows either way.
inline std::set<int> reversing_channels(const std::array<bool, 3>& has_relay, const std::array<int, 3>& relay_sign,
                                        const Vec3& target_a) {
  std::set<int> out;
  for (int i = 0; i < 3; ++i) {
    const auto c = static_cast<std::size_t>(i);
    if (has_relay[c] && target_a(i) != 0 && (target_a(i) > 0 ? 1 : -1) != relay_sign[c]) out.insert(i);
  }
  return out;
}

}  // namespace helmcal::hardware

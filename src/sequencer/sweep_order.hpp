#pragma once
// The order a sweep visits its points. The point ids stay those of the sphere set (so data and
// resume do not depend on the order); only the path changes. The equal-area set steps the
// azimuth by the golden angle, so in index order consecutive targets are ~100 uT apart and each
// step is a 2-3 A ramp; a nearest-neighbour path keeps the steps near the point spacing, which
// cuts the ramp time (and coil heating) several-fold.
#include <array>
#include <vector>

#include "hardware/units.hpp"
#include "sequencer/procedure.hpp"
#include "sequencer/supply_figures.hpp"

namespace helmcal::sequencer {

// Greedy nearest-neighbour tour from point 0; a permutation of 0..n-1.
std::vector<long> nearest_neighbour_order(const std::vector<hardware::Vec3>& directions);

// For a supply whose channels `relayed` reverse by polarity relays, from each point's currents:
// the points grouped by the signs of their relayed channels, the groups visited in a Gray-code
// walk from all-positive (the relays' rest after activation), so one relay switches between
// consecutive groups, and a nearest-neighbour path in current inside each group, from the point
// nearest where the last group ended (zero current at the start). A reversal costs the driver a
// ramp to zero, the outputs off, the relay and the outputs on: along the sphere's nearest-neighbour
// path about every third point reversed a channel; this walk reverses each at most once per group
// change. Without relayed channels: nearest neighbour in current from zero. A permutation of
// 0..n-1, the same for the same currents (resume computes it again from the journal's E_hat and K).
std::vector<long> relay_aware_order(const std::vector<hardware::Vec3>& currents_a, const std::array<bool, 3>& relayed);

// The order a sweep step visits its points: index order (`order: index`); else, on a lab whose
// channels `relayed` reverse by relays, the relay-aware walk of the currents I = K^-1 (R b - E_hat)
// (the estimate, before E_hat is known, takes E_hat = 0); else nearest neighbour on the sphere.
std::vector<long> sweep_visit_order(const SweepStep& step, const std::vector<hardware::Vec3>& directions,
                                    const hardware::Mat3& matrix_ut_per_a, const hardware::Vec3& earth_field_ut,
                                    const std::array<bool, 3>& relayed);

// Which channels reverse by a polarity relay, from the supply's figures.
std::array<bool, 3> relayed_channels(const SupplyFigures& supply);

}  // namespace helmcal::sequencer


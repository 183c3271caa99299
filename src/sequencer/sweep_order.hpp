#pragma once
// The order a sweep visits its points. The point ids stay those of the sphere set (so data and
// resume do not depend on the order); only the path changes. The equal-area set steps the
// azimuth by the golden angle, so in index order consecutive targets are ~100 uT apart and each
// step is a 2-3 A ramp; a nearest-neighbour path keeps the steps near the point spacing, which
// cuts the ramp time (and coil heating) several-fold.
#include <vector>

#include "hardware/units.hpp"

namespace helmcal::sequencer {

// Greedy nearest-neighbour tour from point 0; a permutation of 0..n-1.
std::vector<long> nearest_neighbour_order(const std::vector<hardware::Vec3>& directions);

}  // namespace helmcal::sequencer

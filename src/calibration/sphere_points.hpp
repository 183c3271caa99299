#pragma once
// Field directions for a calibration sweep: unit vectors over the sphere.
#include <cstdint>
#include <vector>

#include "calibration/constants.hpp"

namespace helmcal::calibration {

// The paper's set: n horizontal slices of equal area (z_i = 1 - (2i + 1) / n), one point per
// slice, azimuth stepped by the golden angle pi (3 - sqrt 5) so neighbours do not line up.
std::vector<Vec3> equal_area_points(int n);

// n directions uniform on the sphere (z uniform in [-1, 1], azimuth uniform), reproducible from
// the seed.
std::vector<Vec3> uniform_random_points(int n, std::uint64_t seed);

}  // namespace helmcal::calibration

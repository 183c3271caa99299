#pragma once

#include <numbers>

namespace helmcal::orbit {

// Degrees to radians, for the angles of TLEs, Kepler elements, IGRF and geodetic coordinates.
inline constexpr double kDegToRad = std::numbers::pi / 180.0;

}  // namespace helmcal::orbit

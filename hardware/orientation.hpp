#pragma once
// Fixture orientations of the paper's procedure, and the current flips that go with them.
// R maps the sensor frame to the coil frame. With the satellite turned by R, commanding the coil
// field R b puts b in the sensor frame; R = diag(s) with s = +-1, so R b flips the sign of the
// currents' field on the turned axes: "x,y flipped" for the turn about z.
#include <optional>
#include <string>
#include <string_view>

#include "hardware/units.hpp"

namespace helmcal::hardware {

enum class Orientation { initial, z180, y180, x180 };

// diag(1,1,1), diag(-1,-1,1), diag(-1,1,-1), diag(1,-1,-1).
Mat3 rotation(Orientation o);
std::string_view to_string(Orientation o);            // "initial", "z180", "y180", "x180"
std::optional<Orientation> parse_orientation(std::string_view text);
std::string_view describe(Orientation o);             // "turned 180 deg about z" for operators

}  // namespace helmcal::hardware

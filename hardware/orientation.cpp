#include "hardware/orientation.hpp"

namespace helmcal::hardware {

Mat3 rotation(Orientation o) {
  switch (o) {
    case Orientation::initial: return Vec3(1, 1, 1).asDiagonal();
    case Orientation::z180: return Vec3(-1, -1, 1).asDiagonal();
    case Orientation::y180: return Vec3(-1, 1, -1).asDiagonal();
    case Orientation::x180: return Vec3(1, -1, -1).asDiagonal();
  }
  return Mat3::Identity();
}

std::string_view to_string(Orientation o) {
  switch (o) {
    case Orientation::initial: return "initial";
    case Orientation::z180: return "z180";
    case Orientation::y180: return "y180";
    case Orientation::x180: return "x180";
  }
  return "initial";
}

std::optional<Orientation> parse_orientation(std::string_view text) {
  for (auto o : {Orientation::initial, Orientation::z180, Orientation::y180, Orientation::x180}) {
    if (text == to_string(o)) return o;
  }
  return std::nullopt;
}

std::string_view describe(Orientation o) {
  switch (o) {
    case Orientation::initial: return "in its initial position";
    case Orientation::z180: return "turned 180 deg about z";
    case Orientation::y180: return "turned 180 deg about y";
    case Orientation::x180: return "turned 180 deg about x";
  }
  return "";
}

}  // namespace helmcal::hardware

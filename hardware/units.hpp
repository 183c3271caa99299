#pragma once
// Small shared vocabulary of the hardware layer.
#include <Eigen/Core>
#include <array>

namespace helmcal::hardware {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

enum class Axis { x = 0, y = 1, z = 2 };
inline constexpr std::array<const char*, 3> kAxisNames{"x", "y", "z"};

}  // namespace helmcal::hardware

#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace helmcal::live {

// A vector as the page reads it: a JSON array [x, y, z].
inline nlohmann::json json_vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v(0), v(1), v(2)}); }

}  // namespace helmcal::live

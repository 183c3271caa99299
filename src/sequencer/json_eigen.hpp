#pragma once
// Eigen vectors and matrices as JSON arrays, for the run folder's files.
#include <nlohmann/json.hpp>

#include "hardware/units.hpp"

namespace helmcal::sequencer {

inline nlohmann::json vec_json(const hardware::Vec3& v) { return {v(0), v(1), v(2)}; }
inline nlohmann::json mat_json(const hardware::Mat3& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rows.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return rows;
}
// Any Eigen 3-vector or 3x3 expression (a * v, -v, K.col(j)) is evaluated first.
template <typename Derived>
nlohmann::json to_json_array(const Eigen::MatrixBase<Derived>& e) {
  if constexpr (Derived::ColsAtCompileTime == 1) {
    return vec_json(hardware::Vec3(e));
  } else {
    return mat_json(hardware::Mat3(e));
  }
}
inline hardware::Vec3 vec3_from_json(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}
inline hardware::Mat3 mat3_from_json(const nlohmann::json& j) {
  hardware::Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) m(i, k) = j.at(i).at(k).get<double>();
  return m;
}

}  // namespace helmcal::sequencer

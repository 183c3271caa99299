#include "runfolder/json_values.hpp"

#include <cmath>
#include <limits>

namespace helmcal::runfolder {

using nlohmann::json;

json number_json(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json vec3_json(const Vec3& v) { return json::array({number_json(v(0)), number_json(v(1)), number_json(v(2))}); }

json mat3_json(const Mat3& m) {
  json rows = json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(json::array({number_json(m(i, 0)), number_json(m(i, 1)), number_json(m(i, 2))}));
  return rows;
}

double number_from(const json& j) {
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  return j.get<double>();  // throws type_error for anything but a number
}

Vec3 vec3_from(const json& j) {
  if (!j.is_array() || j.size() != 3) {
    throw json::type_error::create(302, "expected an array of 3 numbers, got " + j.dump(), &j);
  }
  return {number_from(j[0]), number_from(j[1]), number_from(j[2])};
}

Mat3 mat3_from(const json& j) {
  if (!j.is_array() || j.size() != 3) {
    throw json::type_error::create(302, "expected a 3x3 array (rows), got " + j.dump(), &j);
  }
  Mat3 m;
  for (int i = 0; i < 3; ++i) m.row(i) = vec3_from(j[i]).transpose();
  return m;
}

const json& array_at(const json& j, const char* key) {
  const json& v = j.at(key);
  if (!v.is_array()) throw json::type_error::create(302, std::string(key) + " must be a list, got " + v.dump(), &v);
  return v;
}

}  // namespace helmcal::runfolder

#pragma once
// The JSON shapes the run folder's files share: 3-vectors and 3x3 matrices as arrays (rows first),
// and non-finite numbers as null, read back as NaN (as calibration.json does), so a NaN from a
// degenerate estimate is shown as such rather than making the whole file unreadable.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "calibration/earth_field.hpp"

namespace helmcal::runfolder {

using calibration::Mat3;
using calibration::Vec3;

nlohmann::json number_json(double value);
nlohmann::json vec3_json(const Vec3& v);
nlohmann::json mat3_json(const Mat3& m);

// Throw nlohmann::json::exception (type_error, out_of_range) naming the problem when the shape is
// wrong: the report turns that into a note about the file.
double number_from(const nlohmann::json& j);
Vec3 vec3_from(const nlohmann::json& j);
Mat3 mat3_from(const nlohmann::json& j);
// j[key], which must be an array (a list of records).
const nlohmann::json& array_at(const nlohmann::json& j, const char* key);

// A key that only some records have: absent in the file <-> std::nullopt.
template <typename T, typename ToJson>
void put_optional(nlohmann::json& j, const char* key, const std::optional<T>& value, ToJson to_json) {
  if (value) j[key] = to_json(*value);
}
template <typename T, typename FromJson>
std::optional<T> get_optional(const nlohmann::json& j, const char* key, FromJson from_json) {
  if (!j.contains(key)) return std::nullopt;
  return from_json(j.at(key));
}

}  // namespace helmcal::runfolder

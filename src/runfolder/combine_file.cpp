#include "runfolder/combine_file.hpp"

namespace helmcal::runfolder {

using nlohmann::json;

namespace {

json method_json(const CombineMethodRecord& m) {
  json j = {{"method", m.method}, {"samples", m.samples}};
  auto same = [](const auto& v) { return json(v); };
  put_optional(j, "orientations", m.orientations, same);
  put_optional(j, "residual_factor", m.residual_factor, mat3_json);
  put_optional(j, "points_left_out", m.points_left_out, same);
  put_optional(j, "offsets", m.offsets, vec3_json);
  put_optional(j, "offsets_ut", m.offsets_ut, vec3_json);
  put_optional(j, "offsets_sigma_ut", m.offsets_sigma_ut, vec3_json);
  put_optional(j, "after_std_ut", m.after_std_ut, number_json);
  put_optional(j, "after_pp_ut", m.after_pp_ut, number_json);
  put_optional(j, "residual_field_ut", m.residual_field_ut, vec3_json);
  put_optional(j, "residual_sigma_ut", m.residual_sigma_ut, vec3_json);
  put_optional(j, "offset_bias_ut", m.offset_bias_ut, vec3_json);
  put_optional(j, "converged", m.converged, same);
  put_optional(j, "error", m.error, same);
  return j;
}

CombineMethodRecord combine_method_from(const json& j) {
  CombineMethodRecord m;
  m.method = j.at("method").get<std::string>();
  m.samples = j.at("samples").get<long>();
  m.orientations = get_optional<std::vector<std::string>>(
      j, "orientations", [](const json& v) { return v.get<std::vector<std::string>>(); });
  m.residual_factor = get_optional<Mat3>(j, "residual_factor", mat3_from);
  m.points_left_out =
      get_optional<std::vector<long>>(j, "points_left_out", [](const json& v) { return v.get<std::vector<long>>(); });
  m.offsets = get_optional<Vec3>(j, "offsets", vec3_from);
  m.offsets_ut = get_optional<Vec3>(j, "offsets_ut", vec3_from);
  m.offsets_sigma_ut = get_optional<Vec3>(j, "offsets_sigma_ut", vec3_from);
  m.after_std_ut = get_optional<double>(j, "after_std_ut", number_from);
  m.after_pp_ut = get_optional<double>(j, "after_pp_ut", number_from);
  m.residual_field_ut = get_optional<Vec3>(j, "residual_field_ut", vec3_from);
  m.residual_sigma_ut = get_optional<Vec3>(j, "residual_sigma_ut", vec3_from);
  m.offset_bias_ut = get_optional<Vec3>(j, "offset_bias_ut", vec3_from);
  m.converged = get_optional<bool>(j, "converged", [](const json& v) { return v.get<bool>(); });
  m.error = get_optional<std::string>(j, "error", [](const json& v) { return v.get<std::string>(); });
  return m;
}

}  // namespace

void to_json(json& j, const CombineFile& f) {
  json methods = json::array();
  for (const CombineMethodRecord& m : f.methods) methods.push_back(method_json(m));
  j = {{"schema_version", f.schema_version},
       {"field_ut", number_json(f.field_ut)},
       {"used_for_dataset", f.used_for_dataset},
       {"methods", methods}};
  put_optional(j, "residual_field_ut", f.residual_field_ut, vec3_json);
  put_optional(j, "residual_field_source", f.residual_field_source, [](const std::string& s) { return json(s); });
}

void from_json(const json& j, CombineFile& f) {
  f.schema_version = read_schema_version(j, CombineFile::kFileName);
  f.field_ut = number_from(j.at("field_ut"));
  f.used_for_dataset = j.at("used_for_dataset").get<std::string>();
  f.methods.clear();
  for (const json& m : array_at(j, "methods")) f.methods.push_back(combine_method_from(m));
  f.residual_field_ut = get_optional<Vec3>(j, "residual_field_ut", vec3_from);
  f.residual_field_source =
      get_optional<std::string>(j, "residual_field_source", [](const json& v) { return v.get<std::string>(); });
}

}  // namespace helmcal::runfolder

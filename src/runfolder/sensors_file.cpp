#include "runfolder/sensors_file.hpp"

namespace helmcal::runfolder {

using nlohmann::json;

void to_json(json& j, const SensorsFile& f) {
  json sensors = json::array();
  for (const SensorEntry& s : f.sensors) {
    json e = {{"name", s.name}, {"type", s.type}, {"device", s.device}, {"mounting", s.mounting},
              {"left_out", s.left_out}};
    put_optional(e, "position_m", s.position_m, vec3_json);
    if (s.coil_field_departure) e["coil_field_departure"] = *s.coil_field_departure;
    if (s.coil_field_error_ut) e["coil_field_error_ut"] = *s.coil_field_error_ut;
    sensors.push_back(e);
  }
  j = {{"schema_version", f.schema_version}, {"coil_geometry", f.coil_geometry}, {"sensors", sensors}};
}

void from_json(const json& j, SensorsFile& f) {
  f.schema_version = read_schema_version(j, SensorsFile::kFileName);
  f.coil_geometry = j.at("coil_geometry").get<std::string>();
  f.sensors.clear();
  for (const json& e : j.at("sensors")) {
    SensorEntry s;
    s.name = e.at("name").get<std::string>();
    s.type = e.at("type").get<std::string>();
    s.device = e.at("device").get<std::string>();
    s.mounting = e.at("mounting").get<std::string>();
    s.left_out = e.at("left_out").get<std::string>();
    s.position_m = get_optional<Vec3>(e, "position_m", vec3_from);
    if (e.contains("coil_field_departure")) s.coil_field_departure = e.at("coil_field_departure").get<double>();
    if (e.contains("coil_field_error_ut")) s.coil_field_error_ut = e.at("coil_field_error_ut").get<double>();
    f.sensors.push_back(s);
  }
}

}  // namespace helmcal::runfolder

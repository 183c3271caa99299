#include "runfolder/playback_file.hpp"

namespace helmcal::runfolder {

using nlohmann::json;

namespace {

json method_json(const PlaybackCalibrationMethod& m) {
  return {
      {"method", m.method},
      {"updates", m.updates},
      {"error_rms_ut", vec3_json(m.rms_ut)},
      {"error_max_abs_ut", vec3_json(m.max_abs_ut)},
      {"error_rms_norm_ut", number_json(m.rms_norm_ut)},
      {"heading_rms_deg", number_json(m.heading_rms_deg)},
      {"heading_max_deg", number_json(m.heading_max_deg)},
  };
}

PlaybackCalibrationMethod playback_method_from(const json& j) {
  PlaybackCalibrationMethod m;
  m.method = j.at("method").get<std::string>();
  m.updates = j.at("updates").get<long>();
  m.rms_ut = vec3_from(j.at("error_rms_ut"));
  m.max_abs_ut = vec3_from(j.at("error_max_abs_ut"));
  m.rms_norm_ut = number_from(j.at("error_rms_norm_ut"));
  m.heading_rms_deg = number_from(j.at("heading_rms_deg"));
  m.heading_max_deg = number_from(j.at("heading_max_deg"));
  return m;
}

}  // namespace

void to_json(json& j, const PlaybackFile& f) {
  j = {
      {"schema_version", f.schema_version},
      {"profile", f.profile},
      {"speed", f.speed},
      {"loop", f.loop},
      {"updates", f.updates},
      {"updates_this_invocation", f.updates_this_invocation},
      {"fixture_to_coil", mat3_json(f.fixture_to_coil)},
      {"ambient_start_ut", vec3_json(f.ambient_start_ut)},
      {"ambient_end_ut", vec3_json(f.ambient_end_ut)},
      {"ambient_drift_ut", vec3_json(f.ambient_drift_ut)},
      {"ambient_drift_norm_ut", number_json(f.ambient_drift_norm_ut)},
      {"tracking_rms_ut", number_json(f.tracking_rms_ut)},
      {"timing_error_p99_ms", number_json(f.timing_error_p99_ms)},
      {"timing_error_max_ms", number_json(f.timing_error_max_ms)},
      {"time", f.time},
  };
  if (f.cage) {
    j["cage_file"] = f.cage->file;
    j["cage_time"] = f.cage->time;
    j["cage_earth_field_ut"] = vec3_json(f.cage->earth_field_ut);
    j["drift_since_cage_ut"] = vec3_json(f.cage->drift_ut);
    j["drift_since_cage_norm_ut"] = number_json(f.cage->drift_ut.norm());
  }
  if (f.calibration_check) {
    json methods = json::array();
    for (const auto& m : f.calibration_check->methods) methods.push_back(method_json(m));
    j["calibration_check"] = {{"file", f.calibration_check->file}, {"methods", methods}};
  }
}

void from_json(const json& j, PlaybackFile& f) {
  f.schema_version = read_schema_version(j, PlaybackFile::kFileName);
  f.profile = j.at("profile").get<std::string>();
  f.speed = number_from(j.at("speed"));
  f.loop = j.at("loop").get<int>();
  f.updates = j.at("updates").get<long>();
  f.updates_this_invocation = j.at("updates_this_invocation").get<long>();
  f.fixture_to_coil = mat3_from(j.at("fixture_to_coil"));
  f.ambient_start_ut = vec3_from(j.at("ambient_start_ut"));
  f.ambient_end_ut = vec3_from(j.at("ambient_end_ut"));
  f.ambient_drift_ut = vec3_from(j.at("ambient_drift_ut"));
  f.ambient_drift_norm_ut = number_from(j.at("ambient_drift_norm_ut"));
  f.tracking_rms_ut = number_from(j.at("tracking_rms_ut"));
  f.timing_error_p99_ms = number_from(j.at("timing_error_p99_ms"));
  f.timing_error_max_ms = number_from(j.at("timing_error_max_ms"));
  f.time = j.at("time").get<std::string>();
  f.cage.reset();
  if (j.contains("cage_file")) {
    PlaybackCage c;
    c.file = j.at("cage_file").get<std::string>();
    c.time = j.at("cage_time").get<std::string>();
    c.earth_field_ut = vec3_from(j.at("cage_earth_field_ut"));
    c.drift_ut = vec3_from(j.at("drift_since_cage_ut"));
    f.cage = c;
  }
  f.calibration_check.reset();
  if (j.contains("calibration_check")) {
    const json& c = j.at("calibration_check");
    PlaybackCalibrationCheck check;
    check.file = c.at("file").get<std::string>();
    for (const json& m : array_at(c, "methods")) check.methods.push_back(playback_method_from(m));
    f.calibration_check = check;
  }
}

}  // namespace helmcal::runfolder

#include "runfolder/earth_field_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace helmcal::runfolder {

using nlohmann::json;

namespace {

json reversals_json(const std::vector<ReversalRecord>& records, const char* reading_key) {
  json reversals = json::array();
  for (const ReversalRecord& r : records) {
    reversals.push_back({{"axis", r.axis},
                         {"current_a", number_json(r.current_a)},
                         {reading_key, vec3_json(r.reference_ut)},
                         {"sem_ut", vec3_json(r.sem_ut)},
                         {"samples", r.samples}});
  }
  return reversals;
}

std::vector<ReversalRecord> reversals_from(const json& j, const char* reading_key) {
  std::vector<ReversalRecord> out;
  for (const json& r : array_at(j, "reversals")) {
    out.push_back({r.at("axis").get<std::string>(), number_from(r.at("current_a")), vec3_from(r.at(reading_key)),
                   vec3_from(r.at("sem_ut")), r.at("samples").get<int>()});
  }
  return out;
}

json monitor_json(const MonitorBaselineRecord& m) {
  return {{"position_m", vec3_json(m.position_m)},
          {"earth_field_ut", vec3_json(m.earth_field_ut)},
          {"earth_field_sigma_ut", vec3_json(m.earth_field_sigma_ut)},
          {"coil_matrix_ut_per_a", mat3_json(m.coil_matrix_ut_per_a)},
          {"coil_matrix_sigma_ut_per_a", mat3_json(m.coil_matrix_sigma_ut_per_a)},
          {"samples", m.samples},
          {"is_reference", m.is_reference},
          {"reversals", reversals_json(m.reversals, "monitor_ut")}};
}

MonitorBaselineRecord monitor_from(const json& j) {
  MonitorBaselineRecord m;
  m.position_m = vec3_from(j.at("position_m"));
  m.earth_field_ut = vec3_from(j.at("earth_field_ut"));
  m.earth_field_sigma_ut = vec3_from(j.at("earth_field_sigma_ut"));
  m.coil_matrix_ut_per_a = mat3_from(j.at("coil_matrix_ut_per_a"));
  m.coil_matrix_sigma_ut_per_a = mat3_from(j.at("coil_matrix_sigma_ut_per_a"));
  m.samples = j.at("samples").get<int>();
  m.reversals = reversals_from(j, "monitor_ut");
  // Written before the reference could be the monitor: a separate instrument.
  m.is_reference = j.contains("is_reference") && j.at("is_reference").get<bool>();
  return m;
}

}  // namespace

void to_json(json& j, const EarthFieldFile& f) {
  const json reversals = reversals_json(f.reversals, "reference_ut");
  json verification = json::array();
  for (const VerificationRecord& v : f.verification) {
    verification.push_back({{"target_ut", vec3_json(v.target_ut)},
                            {"measured_ut", vec3_json(v.measured_ut)},
                            {"error_ut", vec3_json(v.error_ut)},
                            {"current_a", vec3_json(v.current_a)}});
  }
  json checks = json::array();
  for (const calibration::Check& c : f.checks) {
    checks.push_back({{"name", c.name}, {"passed", c.passed}, {"detail", c.detail}});
  }
  j = {
      {"schema_version", f.schema_version},
      {"earth_field_ut", vec3_json(f.earth_field_ut)},
      {"earth_field_sigma_ut", vec3_json(f.earth_field_sigma_ut)},
      {"coil_matrix_ut_per_a", mat3_json(f.coil_matrix_ut_per_a)},
      {"configured_matrix_ut_per_a", mat3_json(f.configured_matrix_ut_per_a)},
      {"matrix_used", f.matrix_used},
      {"reversal_current_a", number_json(f.reversal_current_a)},
      {"samples", f.samples},
      {"settle_s", number_json(f.settle_s)},
      {"reversals", reversals},
      {"verification", verification},
      {"max_verification_error_ut", number_json(f.max_verification_error_ut)},
      {"checks", checks},
      {"time", f.time},
  };
  if (f.monitor) {
    j["monitor"] = monitor_json(*f.monitor);
    j["schema_version"] = std::max(f.schema_version, EarthFieldFile::kSchemaWithMonitor);
  }
}

void from_json(const json& j, EarthFieldFile& f) {
  f.schema_version = read_schema_version(j, EarthFieldFile::kFileName, EarthFieldFile::kSchemaWithMonitor);
  f.earth_field_ut = vec3_from(j.at("earth_field_ut"));
  f.earth_field_sigma_ut = vec3_from(j.at("earth_field_sigma_ut"));
  f.coil_matrix_ut_per_a = mat3_from(j.at("coil_matrix_ut_per_a"));
  f.configured_matrix_ut_per_a = mat3_from(j.at("configured_matrix_ut_per_a"));
  f.matrix_used = j.at("matrix_used").get<std::string>();
  f.reversal_current_a = number_from(j.at("reversal_current_a"));
  f.samples = j.at("samples").get<int>();
  f.settle_s = number_from(j.at("settle_s"));
  f.reversals = reversals_from(j, "reference_ut");
  f.verification.clear();
  for (const json& v : array_at(j, "verification")) {
    f.verification.push_back({vec3_from(v.at("target_ut")), vec3_from(v.at("measured_ut")),
                              vec3_from(v.at("error_ut")), vec3_from(v.at("current_a"))});
  }
  f.max_verification_error_ut = number_from(j.at("max_verification_error_ut"));
  f.checks.clear();
  for (const json& c : array_at(j, "checks")) {
    f.checks.push_back({c.at("name").get<std::string>(), c.at("passed").get<bool>(), c.at("detail").get<std::string>()});
  }
  f.time = j.at("time").get<std::string>();
  f.monitor.reset();
  if (j.contains("monitor")) f.monitor = monitor_from(j.at("monitor"));
}

EarthFieldFile read_earth_field_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read it: give the earth_field.json of a run folder whose earth_field step ran", path));
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str()).get<EarthFieldFile>();
  } catch (const InputError& e) {  // a schema_version this helmcal does not read
    throw InputError(fmt::format("{}: {}", path, e.what()));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not a readable earth_field.json ({}): give the one an earth_field step wrote", path,
                                 e.what()));
  }
}

}  // namespace helmcal::runfolder

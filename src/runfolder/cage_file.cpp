#include "runfolder/cage_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace helmcal::runfolder {

using nlohmann::json;

void to_json(json& j, const CageFile& f) {
  j = {
      {"schema_version", f.schema_version},
      {"earth_field_ut", vec3_json(f.earth_field_ut)},
      {"earth_field_sigma_ut", vec3_json(f.earth_field_sigma_ut)},
      {"coil_matrix_ut_per_a", mat3_json(f.coil_matrix_ut_per_a)},
      {"coil_matrix_sigma_ut_per_a", mat3_json(f.coil_matrix_sigma_ut_per_a)},
      {"matrix_used_ut_per_a", mat3_json(f.matrix_used_ut_per_a)},
      {"matrix_used", f.matrix_used},
      {"time", f.time},
      {"lab_config", f.lab_config},
      {"lab_config_hash", f.lab_config_hash},
  };
}

void from_json(const json& j, CageFile& f) {
  f.schema_version = read_schema_version(j, CageFile::kFileName);
  f.earth_field_ut = vec3_from(j.at("earth_field_ut"));
  f.earth_field_sigma_ut = vec3_from(j.at("earth_field_sigma_ut"));
  f.coil_matrix_ut_per_a = mat3_from(j.at("coil_matrix_ut_per_a"));
  f.coil_matrix_sigma_ut_per_a = mat3_from(j.at("coil_matrix_sigma_ut_per_a"));
  f.matrix_used_ut_per_a = mat3_from(j.at("matrix_used_ut_per_a"));
  f.matrix_used = j.at("matrix_used").get<std::string>();
  f.time = j.at("time").get<std::string>();
  f.lab_config = j.at("lab_config").get<std::string>();
  f.lab_config_hash = j.at("lab_config_hash").get<std::string>();
}

CageFile read_cage_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(fmt::format("{}: cannot read it: give the cage.json of a run folder whose earth_field step ran", path));
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str()).get<CageFile>();
  } catch (const InputError& e) {  // a schema_version this helmcal does not read
    throw InputError(fmt::format("{}: {}", path, e.what()));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not a readable cage.json ({}): give the cage.json an earth_field step wrote, "
                                 "or play without --cage to measure the Earth field again", path, e.what()));
  }
}

}  // namespace helmcal::runfolder

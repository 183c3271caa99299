#include "runfolder/schema.hpp"

#include <fmt/format.h>

#include "common/error.hpp"

namespace helmcal::runfolder {

int read_schema_version(const nlohmann::json& j, const char* file_name) {
  return read_schema_version(j, file_name, kSchemaVersion);
}

int read_schema_version(const nlohmann::json& j, const char* file_name, int newest) {
  if (!j.is_object() || !j.contains("schema_version")) return 1;
  const nlohmann::json& v = j.at("schema_version");
  if (!v.is_number_integer() || v.get<long long>() < 1) {
    throw InputError(fmt::format("{}: schema_version must be a whole number from 1, not {}", file_name, v.dump()));
  }
  const long long version = v.get<long long>();
  if (version > newest) {
    throw InputError(fmt::format("{}: schema_version {} is newer than this helmcal reads ({}): read it with the "
                                 "helmcal that wrote it, or a newer one",
                                 file_name, version, newest));
  }
  return static_cast<int>(version);
}

}  // namespace helmcal::runfolder

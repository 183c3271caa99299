#pragma once
// What every file of the run folder shares: its schema_version, and its text as written.
//
// schema_version counts changes of a file's shape. Files written before the key existed have the
// same shape as version 1, so a missing schema_version reads as 1. A newer version than this
// helmcal knows is refused, so a newer file is never half-understood.
#include <nlohmann/json.hpp>

#include <string>

namespace helmcal::runfolder {

inline constexpr int kSchemaVersion = 1;

// The file's schema_version (1 when absent). Throws InputError naming `file_name` when it is not a
// whole number or newer than kSchemaVersion.
int read_schema_version(const nlohmann::json& j, const char* file_name);
// The same for a file whose own shape has changed since: it reads up to `newest`.
int read_schema_version(const nlohmann::json& j, const char* file_name, int newest);

// The text a run-folder file holds: indented JSON, keys sorted, a final newline.
template <typename File>
std::string file_text(const File& file) {
  return nlohmann::json(file).dump(2) + "\n";
}

}  // namespace helmcal::runfolder

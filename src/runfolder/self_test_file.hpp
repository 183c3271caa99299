#pragma once
// self_test.json: the sensor's built-in self test (step self_test), or why there was none.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "runfolder/json_values.hpp"
#include "runfolder/schema.hpp"

namespace helmcal::runfolder {

struct SelfTestFile {
  static constexpr const char* kFileName = "self_test.json";

  int schema_version = kSchemaVersion;
  bool supported = false;
  bool passed = false;
  // The sensor's raw counts with its positive and negative bias field: only when supported.
  std::optional<Vec3> positive_bias_counts;
  std::optional<Vec3> negative_bias_counts;
  std::string detail;  // the limits used and which axis failed, or why unsupported
  std::string time;    // ISO 8601 UTC
};

void to_json(nlohmann::json& j, const SelfTestFile& f);
// Throws nlohmann::json::exception for a missing key or a wrong type, InputError for a
// schema_version this helmcal does not read.
void from_json(const nlohmann::json& j, SelfTestFile& f);

}  // namespace helmcal::runfolder

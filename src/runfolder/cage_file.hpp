#pragma once
// cage.json: what a playback needs from the cage's characterisation (step earth_field), to be
// reused by `helmcal play --cage FILE` without measuring again: E_hat, K, their 1-sigma, which K
// the compensation uses, when it was measured and on which lab.
#include <nlohmann/json.hpp>

#include <string>

#include "runfolder/json_values.hpp"
#include "runfolder/schema.hpp"

namespace helmcal::runfolder {

struct CageFile {
  static constexpr const char* kFileName = "cage.json";

  int schema_version = kSchemaVersion;
  Vec3 earth_field_ut = Vec3::Zero();                  // E_hat = E + reference offset, coil frame
  Vec3 earth_field_sigma_ut = Vec3::Zero();
  Mat3 coil_matrix_ut_per_a = Mat3::Identity();        // measured
  Mat3 coil_matrix_sigma_ut_per_a = Mat3::Zero();      // 1-sigma of each element, from the reversals' noise
  Mat3 matrix_used_ut_per_a = Mat3::Identity();        // the K the compensation uses (measured or configured)
  std::string matrix_used;                             // "estimated" or "configured"
  std::string time;                                    // ISO 8601 UTC, when measured
  std::string lab_config;                              // path of the lab config
  std::string lab_config_hash;                         // of its text, as in the journal
};

void to_json(nlohmann::json& j, const CageFile& f);
// Throws nlohmann::json::exception for a missing key or a wrong type, InputError for a
// schema_version this helmcal does not read.
void from_json(const nlohmann::json& j, CageFile& f);

// The file at path; InputError (saying what to give instead) when it is missing, not JSON, lacks a
// key or has a newer schema_version.
CageFile read_cage_file(const std::string& path);

}  // namespace helmcal::runfolder

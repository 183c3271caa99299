#pragma once
// earth_field.json: the reversed-current estimate of the Earth field E and the coil matrix K, the
// readings it came from, the verification of the compensation and the checks (step earth_field).
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "calibration/earth_field.hpp"
#include "runfolder/json_values.hpp"
#include "runfolder/schema.hpp"

namespace helmcal::runfolder {

// One reversal: the mean reference reading with +I or -I on one axis.
struct ReversalRecord {
  std::string axis;                  // "x", "y", "z"
  double current_a = 0.0;            // signed
  Vec3 reference_ut = Vec3::Zero();  // mean, coil frame
  Vec3 sem_ut = Vec3::Zero();        // standard error of that mean
  int samples = 0;
};

// One test vector commanded with the compensation, and what the reference saw.
struct VerificationRecord {
  Vec3 target_ut = Vec3::Zero();
  Vec3 measured_ut = Vec3::Zero();
  Vec3 error_ut = Vec3::Zero();      // measured - target
  Vec3 current_a = Vec3::Zero();
};

// The monitor magnetometer's part (a lab with a monitor): its baseline E_m and coil matrix K_m at
// its own place, by the same reversals, read in the same settled windows as the reference. The
// ambient change is then d(t) = m(t) - K_m I(t) - E_m (docs/ambient.md).
struct MonitorBaselineRecord {
  Vec3 position_m = Vec3::Zero();                  // coil frame, as the lab config notes it
  Vec3 earth_field_ut = Vec3::Zero();              // E_m: E + d at the estimate + the monitor's offset
  Vec3 earth_field_sigma_ut = Vec3::Zero();
  Mat3 coil_matrix_ut_per_a = Mat3::Identity();    // K_m
  Mat3 coil_matrix_sigma_ut_per_a = Mat3::Zero();
  int samples = 0;                                 // per reading
  std::vector<ReversalRecord> reversals;           // reference_ut holds the monitor's mean
  // The monitor is the reference itself (`monitor: {use: reference}`), moved to position_m after
  // the estimate at the centre: its reversals were run again there, after the reference's.
  bool is_reference = false;
};

struct EarthFieldFile {
  static constexpr const char* kFileName = "earth_field.json";
  // Version 2 added the monitor's part; a file without one is still written as version 1.
  static constexpr int kSchemaWithMonitor = 2;

  int schema_version = kSchemaVersion;
  Vec3 earth_field_ut = Vec3::Zero();
  Vec3 earth_field_sigma_ut = Vec3::Zero();
  Mat3 coil_matrix_ut_per_a = Mat3::Identity();        // measured
  Mat3 configured_matrix_ut_per_a = Mat3::Identity();  // from the lab config
  std::string matrix_used;                             // "estimated" or "configured"
  double reversal_current_a = 0.0;
  int samples = 0;                                     // per reading
  double settle_s = 0.0;
  std::vector<ReversalRecord> reversals;
  std::vector<VerificationRecord> verification;
  double max_verification_error_ut = 0.0;
  std::vector<calibration::Check> checks;
  std::string time;                                    // ISO 8601 UTC, when written
  std::optional<MonitorBaselineRecord> monitor;        // a lab with a monitor
};

void to_json(nlohmann::json& j, const EarthFieldFile& f);
// Throws nlohmann::json::exception for a missing key or a wrong type, InputError for a
// schema_version this helmcal does not read.
void from_json(const nlohmann::json& j, EarthFieldFile& f);

// The file at path; InputError (saying what to give instead) when it is missing, not JSON, lacks a
// key or has a newer schema_version.
EarthFieldFile read_earth_field_file(const std::string& path);

}  // namespace helmcal::runfolder

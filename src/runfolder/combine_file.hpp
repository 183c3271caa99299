#pragma once
// combine.json: the ways of combining the orientations compared (step combine), so a user sees
// which leaves the least residual field in the data; `used_for_dataset` names the one in
// dataset.csv.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "runfolder/json_values.hpp"
#include "runfolder/schema.hpp"

namespace helmcal::runfolder {

// One method. The averages have orientations, residual_factor and points_left_out; the joint fit
// has residual_sigma_ut and converged. A fit that failed has `error` instead of its figures.
struct CombineMethodRecord {
  std::string method;                            // "three_orientation_average", ..., "joint_fit"
  long samples = 0;
  std::optional<std::vector<std::string>> orientations;
  std::optional<Mat3> residual_factor;           // what of the residual field e stays in the data
  std::optional<std::vector<long>> points_left_out;
  std::optional<Vec3> offsets;                   // A, normalised
  std::optional<Vec3> offsets_ut;
  std::optional<Vec3> offsets_sigma_ut;
  std::optional<double> after_std_ut;
  std::optional<double> after_pp_ut;
  std::optional<Vec3> residual_field_ut;         // joint fit: estimated; average: left in its data
  std::optional<Vec3> residual_sigma_ut;
  std::optional<Vec3> offset_bias_ut;            // average: the bias the residual puts in A
  std::optional<bool> converged;
  std::optional<std::string> error;
};

struct CombineFile {
  static constexpr const char* kFileName = "combine.json";

  int schema_version = kSchemaVersion;
  double field_ut = 0.0;
  std::string used_for_dataset;
  std::vector<CombineMethodRecord> methods;
  std::optional<Vec3> residual_field_ut;         // e, when the joint fit or the offsets give it
  std::optional<std::string> residual_field_source;
};

void to_json(nlohmann::json& j, const CombineFile& f);
// Throws nlohmann::json::exception for a missing key or a wrong type, InputError for a
// schema_version this helmcal does not read.
void from_json(const nlohmann::json& j, CombineFile& f);

}  // namespace helmcal::runfolder

#pragma once
// alignment.json: how the satellite's magnetometers are rotated against each other
// (calibration/relative_alignment.hpp), from each sensor's vector calibration in one campaign:
// every sensor's rotation to the fixture and, per pair (a, b), R_ab = R_a^T R_b (b -> a), its
// angle and 1-sigma, and how far apart the two sensors' corrected fields are at each point.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "calibration/relative_alignment.hpp"
#include "runfolder/json_values.hpp"
#include "runfolder/schema.hpp"

namespace helmcal::runfolder {

struct AlignmentSensorRecord {
  std::string name;
  Mat3 rotation = Mat3::Identity();                  // sensor -> fixture
  Vec3 rotation_sigma_deg = Vec3::Zero();            // about the fixture's x, y, z
  Mat3 rotation_covariance_rad2 = Mat3::Zero();      // fixture frame
};

struct AlignmentPairRecord {
  std::string sensor_a;
  std::string sensor_b;
  Mat3 rotation = Mat3::Identity();                  // R_ab: b's frame -> a's frame
  Vec3 axis = Vec3::Zero();                          // unit, a's frame; zero for no rotation
  double angle_deg = 0.0;
  Vec3 sigma_deg = Vec3::Zero();                     // about a's x, y, z
  double residual_rms_ut = 0.0;                      // |v_a - v_b| over the points, fixture frame
  double residual_max_ut = 0.0;
  std::vector<double> residual_ut;                   // per point, the campaign's point order
};

struct AlignmentFile {
  static constexpr const char* kFileName = "alignment.json";

  int schema_version = kSchemaVersion;
  std::vector<AlignmentSensorRecord> sensors;
  std::vector<AlignmentPairRecord> pairs;
};

// The file for these sensors and their pairs (relative_alignments(sensors)); the sensors'
// corrected vectors are not kept, only the pairs' residuals.
AlignmentFile alignment_file(const std::vector<calibration::AlignmentSensor>& sensors,
                             const std::vector<calibration::RelativeAlignment>& pairs);

// The pairs again, for alignment.h (report/alignment_header.hpp); covariance_rad2 is rebuilt
// from the sensors' covariances when both sensors are in the file, else left with sigma^2 on its
// diagonal.
std::vector<calibration::RelativeAlignment> relative_alignments(const AlignmentFile& file);

void to_json(nlohmann::json& j, const AlignmentFile& f);
// Throws nlohmann::json::exception for a missing key or a wrong type, InputError for a
// schema_version this helmcal does not read or a pair naming a sensor the file does not list.
void from_json(const nlohmann::json& j, AlignmentFile& f);

// Writes file_text(f) to path atomically (common/durable_file.hpp); JobError when it cannot.
void write_alignment_file(const std::string& path, const AlignmentFile& f);

// The file at path; InputError (saying what to give instead) when it is missing, not JSON, lacks a
// key or has a newer schema_version.
AlignmentFile read_alignment_file(const std::string& path);

}  // namespace helmcal::runfolder

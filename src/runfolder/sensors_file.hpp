#pragma once
// sensors.json: the magnetometers a campaign calibrated, in its order (the primary first): their
// type, where they sit and how they are mounted, what the coils' field departs at that place
// from the centre's (the error budget the report puts beside each fit), and whether an optional
// one was left out. Written when the run starts and again when it ends.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "runfolder/json_values.hpp"
#include "runfolder/schema.hpp"

namespace helmcal::runfolder {

struct SensorEntry {
  std::string name;
  std::string type;                 // "hmc5883l_bridge" or "line"
  std::string device;               // its driver's description ("HMC5883L bridge on /dev/ttyUSB0")
  std::string mounting;             // free text from the lab config
  std::optional<Vec3> position_m;   // fixture frame, from the coil centre
  // With the lab's coil geometry: the largest relative departure of the coils' field at the
  // position from the centre's, over every field direction (|K(p) K(0)^-1 - I|_2), and what that
  // is in uT at the sweeps' field magnitude.
  std::optional<double> coil_field_departure;
  std::optional<double> coil_field_error_ut;
  std::string left_out;             // why an optional sensor was left out (empty: it was not)
};

struct SensorsFile {
  static constexpr const char* kFileName = "sensors.json";

  int schema_version = kSchemaVersion;
  std::string coil_geometry;        // e.g. "square, side 1.0/0.95/0.9 m, spacing ..."; empty: none given
  std::vector<SensorEntry> sensors;
};

void to_json(nlohmann::json& j, const SensorsFile& f);
// Throws nlohmann::json::exception for a missing key or a wrong type, InputError for a
// schema_version this helmcal does not read.
void from_json(const nlohmann::json& j, SensorsFile& f);

}  // namespace helmcal::runfolder

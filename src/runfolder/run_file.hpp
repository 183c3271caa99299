#pragma once
// run.json: what ran, on what, and how it ended. Written when the run starts (outcome "running",
// ended null) and again when it ends, so a folder whose run.json still says "running" is a run
// that never finished.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "runfolder/schema.hpp"

namespace helmcal::runfolder {

struct ProcedureRef {
  std::string name;
  std::string path;
  std::string hash;  // of the text as read, which is copied as procedure.yaml
};

struct ConfigRef {
  std::string path;
  std::string hash;  // of the text as read, which is copied as lab.yaml
};

struct RunMetadata {
  std::string name;
  std::string satellite;
  std::string sensor;
  std::string operator_name;  // key "operator"
};

struct Instrument {
  std::string role;    // "supply", "sensor", "reference"
  std::string device;  // how it was reached (port, address)
  std::optional<std::string> identification;  // what the instrument said it is, when it says
};

// What the campaign did with its monitor's ambient change (the procedure's `ambient:`,
// docs/ambient.md): written only for a lab with a monitor, so that the report can draw the
// threshold the points were judged against.
struct AmbientRef {
  std::string mode;           // "off", "watch" or "cancel"
  double threshold_ut = 0.0;
};

struct SoftwareRef {
  std::string name = "helmcal";
  std::string version;
};

struct RunFile {
  static constexpr const char* kFileName = "run.json";

  int schema_version = kSchemaVersion;
  ProcedureRef procedure;
  ConfigRef config;
  RunMetadata metadata;
  std::vector<Instrument> instruments;
  std::string started;               // ISO 8601 UTC
  std::optional<std::string> ended;  // null while running
  std::string outcome;               // "running", "done", "failed", "aborted"
  std::string reason;                // why it failed or was aborted
  bool resumed = false;
  bool simulated = false;
  SoftwareRef software;
  std::optional<AmbientRef> ambient;  // key "ambient", only with a monitor
};

void to_json(nlohmann::json& j, const RunFile& f);
// Throws nlohmann::json::exception for a missing key or a wrong type, InputError for a
// schema_version this helmcal does not read.
void from_json(const nlohmann::json& j, RunFile& f);

}  // namespace helmcal::runfolder

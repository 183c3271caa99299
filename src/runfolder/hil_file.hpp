#pragma once
// hil.json: the summary of a `helmcal hil` session (docs/hil.md), written when serving ends:
// the clients, the sets applied and refused, the latency from a set received to the supply's last
// write done and the read of its statuses after it, the tracking of the reference against the fields asked, the loop rate sustained,
// and each client dropped for its silence with how long after its last message the coils were at
// zero. The rows behind it are hil.csv (hil_rows_file.hpp).
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "runfolder/json_values.hpp"
#include "runfolder/schema.hpp"

namespace helmcal::runfolder {

struct HilTimeout {
  long client = 0;
  double t_s = 0.0;          // when the coils were at zero, on the run's clock
  double zero_after_s = 0.0; // from the client's last message to the coils at zero (timeout included)
};

struct HilFile {
  static constexpr const char* kFileName = "hil.json";

  int schema_version = kSchemaVersion;
  double budget_hz = 0.0;
  int client_timeout_ms = 0;
  long clients = 0;
  long updates = 0;           // sets applied
  long refused = 0;           // lines refused (sets and others)
  // The loop's sets (those commanded without waiting for the coils to settle, every set of a
  // connection after its first): from a set received to the supply's last setpoint write answered
  // (NaN: none), and to its statuses read after that write, when the reply goes out.
  double latency_p50_ms = 0.0;
  double latency_p99_ms = 0.0;
  double latency_max_ms = 0.0;
  double reply_p99_ms = 0.0;
  // The sets that ramped and waited for the coils to settle (a connection's first, a polarity
  // reversal): how many, and the longest from received to settled (NaN: none).
  long settled_sets = 0;
  double settled_max_ms = 0.0;
  double rate_hz = 0.0;         // sets applied per s while a client kept sending (NaN: fewer than 2)
  long tracked = 0;             // applied sets with a reference sample while held
  Vec3 tracking_rms_ut = Vec3::Zero();  // reference - field asked, per axis
  double tracking_rms_norm_ut = 0.0;
  std::vector<HilTimeout> timeouts;
  std::string ended;            // why serving ended
  std::string time;             // ISO 8601 UTC, written
};

void to_json(nlohmann::json& j, const HilFile& f);
// Throws nlohmann::json::exception for a missing key or a wrong type, InputError for a
// schema_version this helmcal does not read.
void from_json(const nlohmann::json& j, HilFile& f);

}  // namespace helmcal::runfolder

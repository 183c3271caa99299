#pragma once
// journal.jsonl's records, one struct per kind. The sequencer appends them (one JSON object a
// line, each fsync'd) and resume reads them back; the "event" key names the kind:
//   start      a run or a resume began; csv_bytes = measurements.csv's size then; schema_version
//   state      a change of the run's state
//   point      one sweep point is durable: its rows in measurements.csv end at csv_bytes, and
//              csv_rows carries those rows' text, so resume can restore rows the csv lost
//   step_done  a step finished, with what resume needs of its results
//   end        the run ended
//   guardian   the guardian process (helmcal guard) made the coils safe after helmcal ended
//              without a clean exit; resume reads past it
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "calibration/sample.hpp"

namespace helmcal::runfolder {

using calibration::Vec3;
using Mat3 = Eigen::Matrix3d;

struct StartRecord {
  std::string procedure_hash;
  std::string config_hash;
  bool resume = false;
  std::string time;
  std::uint64_t csv_bytes = 0;
};

struct StateRecord {
  std::string from;
  std::string to;
  std::string reason;
  std::string time;
};

struct PointRecord {
  int step = 0;
  std::string orientation;
  long point = 0;
  std::uint64_t csv_bytes = 0;  // measurements.csv's size with this point's rows
  // The rows exactly as appended to measurements.csv. Absent in journals written before the
  // journal carried them (resume then trusts the csv as it is).
  std::optional<std::string> csv_rows;
};

struct StepDoneRecord {
  int step = 0;
  std::string kind;
  std::string time;
  // earth_field steps: the estimate and the coil matrix the sweeps use.
  std::optional<Vec3> earth_field_ut;
  std::optional<Mat3> matrix_used_ut_per_a;
  // With a monitor: its baseline E_m and K_m, so a resumed run's d(t) is the unbroken one's.
  std::optional<Vec3> monitor_earth_field_ut;
  std::optional<Mat3> monitor_matrix_ut_per_a;
};

struct EndRecord {
  std::string outcome;
  std::string reason;
  std::string time;
};

struct GuardianRecord {
  std::string action;  // "made safe", or "FAILED to make safe"
  std::string detail;  // what it found and did: readback before and after, outputs
  std::string time;
};

using JournalRecord =
    std::variant<StartRecord, StateRecord, PointRecord, StepDoneRecord, EndRecord, GuardianRecord>;

// {"event": ..., the record's keys}.
nlohmann::json to_json(const JournalRecord& record);
// Throws nlohmann::json::exception for a missing or mistyped key and std::invalid_argument for
// an unknown event.
JournalRecord journal_record_from_json(const nlohmann::json& j);

}  // namespace helmcal::runfolder

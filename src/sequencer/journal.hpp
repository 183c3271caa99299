#pragma once
// journal.jsonl: the run's state journal, one JSON object a line, each fsync'd before the engine
// moves on. Resume reads it to know which steps and points are complete. The records are typed
// in runfolder/journal_records.hpp. A point is durable with one sync: its record carries its
// measurements.csv rows (appended to the csv without a sync of its own), so resume can restore
// the csv from the journal (measurements_repair.hpp).
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/durable_file.hpp"
#include "runfolder/journal_records.hpp"

namespace helmcal::sequencer {

class Journal {
 public:
  explicit Journal(const std::string& path) : file_(path) {}
  // One line, on disk when it returns.
  void append(const runfolder::JournalRecord& record);

 private:
  AppendFile file_;
};

// What a journal says about a run, for --resume.
struct JournalSummary {
  std::optional<std::string> procedure_hash;
  std::optional<std::string> config_hash;
  std::set<int> steps_done;
  std::map<int, runfolder::StepDoneRecord> step_results;  // step index -> its step_done record
  std::map<int, std::set<long>> points_done;              // sweep step index -> points on disk
  std::vector<runfolder::PointRecord> points;             // every point record, in journal order
  std::uint64_t csv_bytes = 0;                            // measurements.csv size at the last confirmed point
  std::optional<std::string> outcome;                     // of the last end record
};

// Reads the journal; a torn last line (a crash mid-write) is ignored. Throws InputError when the
// file is missing or a complete line is not a journal record.
JournalSummary read_journal(const std::string& path);

// FNV-1a 64-bit of a text as 16 hex digits: detects an edited procedure or config on resume
// (a change detector, not a security measure).
std::string text_hash(const std::string& text);

}  // namespace helmcal::sequencer

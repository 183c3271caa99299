#pragma once
// The names of the run folder's files that have no typed file of their own here. The typed ones
// carry theirs as kFileName (RunFile, MeasurementsFile, CalibrationFile, DatasetFile, ...).
#include <filesystem>
#include <string>

namespace helmcal::runfolder {

// The run's journal: one synced record per point (sequencer/journal.hpp, journal_records.hpp).
inline constexpr const char* kJournalFileName = "journal.jsonl";
// Copies of the procedure and the lab config the run started with: resume compares their hashes.
inline constexpr const char* kProcedureFileName = "procedure.yaml";
inline constexpr const char* kLabConfigFileName = "lab.yaml";
// The run's log, as the terminal showed it.
inline constexpr const char* kCampaignLogFileName = "campaign.log";
// The HTML report (src/report).
inline constexpr const char* kReportFileName = "report.html";
// `helmcal play`: the profile it started with, which a resume from the folder plays.
inline constexpr const char* kPlaybackProfileFileName = "profile.csv";
// The C header the flight software includes (src/report writes it from calibration.json).
inline constexpr const char* kCHeaderFileName = "calibration.h";
// With two or more sensors' vector fits: their rotations against each other (from alignment.json).
inline constexpr const char* kAlignmentHeaderFileName = "alignment.h";

// A campaign of several sensors: each sensor's own files (self_test.json, combine.json,
// dataset.csv, calibration.json, calibration.h) in sensors/NAME/. The primary's are also at the
// top, where a one-sensor run has them, so every reader of a one-sensor run reads it unchanged.
inline constexpr const char* kSensorsDirName = "sensors";
inline std::filesystem::path sensor_dir(const std::filesystem::path& run_dir, const std::string& sensor) {
  return run_dir / kSensorsDirName / sensor;
}

}  // namespace helmcal::runfolder

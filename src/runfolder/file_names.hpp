#pragma once
// The names of the run folder's files that have no typed file of their own here. The typed ones
// carry theirs as kFileName (RunFile, MeasurementsFile, CalibrationFile, DatasetFile, ...).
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

}  // namespace helmcal::runfolder

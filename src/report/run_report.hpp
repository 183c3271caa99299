#pragma once
// The report of a run folder: report.html, figures/*.svg and calibration.h, each written
// atomically. Called by the sequencer at the end of a run and by `helmcal report RUN_DIR`.
#include <string>

namespace helmcal::report {

// Reads what the run folder holds (any file may be missing: the report then says so) and writes
// the report files into it. Throws InputError when run_dir is not a folder, JobError when a file
// cannot be written. calibration.h is written only when calibration.json is readable.
void write_run_report(const std::string& run_dir);

}  // namespace helmcal::report

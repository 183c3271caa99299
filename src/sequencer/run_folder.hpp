#pragma once
// The run folder: runs/<YYYYmmdd-HHMMSS>-<name>/ (or --out), created without ever clobbering an
// existing one, with copies of the procedure and the lab config.
#include <chrono>
#include <optional>
#include <string>

namespace helmcal::sequencer {

// `out` when given (it must not exist, or be an empty folder), else `<runs_root>/<stamp>-<name>`
// with -2, -3, ... appended if a run started in the same second. Throws InputError for an --out
// that holds files.
std::string create_run_folder(const std::optional<std::string>& out, const std::string& runs_root,
                              const std::string& name, std::chrono::system_clock::time_point now);

// Writes procedure.yaml and lab.yaml (the texts as read) into the folder.
void copy_inputs(const std::string& run_dir, const std::string& procedure_text, const std::string& config_text);

// A whole text file; InputError naming the path when it cannot be read.
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace helmcal::sequencer

#include "app/resume_inputs.hpp"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "runfolder/file_names.hpp"
#include "runfolder/run_file.hpp"
#include "sequencer/run_folder.hpp"

namespace helmcal::app {

namespace fs = std::filesystem;

namespace {

bool is_file(const std::string& path) {
  std::error_code ec;
  return !path.empty() && fs::is_regular_file(path, ec);
}

// Every file the procedure's steps name is there (a missing one still gets its own message later).
bool named_files_exist(const sequencer::Procedure& p) {
  for (const auto& step : p.steps) {
    if (const auto* s = std::get_if<sequencer::PlaybackStep>(&step.body)) {
      if (!is_file(s->profile) || (!s->calibration.empty() && !is_file(s->calibration))) return false;
    }
  }
  return true;
}

}  // namespace

RunFolderCopies read_run_folder_copies(const std::string& run_dir, const std::string& command) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) throw InputError("--resume " + run_dir + ": no such run folder");
  RunFolderCopies c;
  c.run_dir = run_dir;
  c.procedure_copy = (fs::path(run_dir) / runfolder::kProcedureFileName).string();
  c.config_copy = (fs::path(run_dir) / runfolder::kLabConfigFileName).string();
  const std::string full_form = command == "play" ? "helmcal play PROFILE --config LAB [...] --resume " + run_dir
                                                  : "helmcal run PROCEDURE --config LAB --resume " + run_dir;
  for (const auto& [copy, what] : {std::pair{c.procedure_copy, "procedure"}, std::pair{c.config_copy, "lab config"}}) {
    if (!is_file(copy)) {
      throw InputError("--resume " + run_dir + ": the run folder has no " + fs::path(copy).filename().string() +
                       " (the copy of the " + what + " the run started with), so it cannot be resumed from the "
                       "folder alone: give the inputs it started with, `" + full_form + "`");
    }
  }
  const std::string run_json = (fs::path(run_dir) / runfolder::RunFile::kFileName).string();
  if (is_file(run_json)) {
    try {
      std::ifstream in(run_json);
      runfolder::RunFile run = nlohmann::json::parse(in).get<runfolder::RunFile>();
      c.procedure_path = run.procedure.path;
      c.config_path = run.config.path;
    } catch (const std::exception&) {
      // Unreadable: the copies are resolved from the run folder alone.
    }
  }
  return c;
}

sequencer::Procedure procedure_from_copy(const RunFolderCopies& copies, bool earth_field_given) {
  const std::string text = sequencer::read_text_file(copies.procedure_copy, "procedure copy");
  if (copies.procedure_path.empty()) return sequencer::parse_procedure(text, copies.procedure_copy, earth_field_given);
  sequencer::Procedure original = sequencer::parse_procedure(text, copies.procedure_path, earth_field_given);
  if (named_files_exist(original)) return original;
  sequencer::Procedure here = sequencer::parse_procedure(text, copies.procedure_copy, earth_field_given);
  return named_files_exist(here) ? here : original;
}

ResumedConfig config_from_copy(const RunFolderCopies& copies) {
  if (is_file(copies.config_path) &&
      sequencer::read_text_file(copies.config_path, "lab config") ==
          sequencer::read_text_file(copies.config_copy, "lab config copy")) {
    return {copies.config_path, ""};
  }
  return {copies.config_copy, copies.config_path};
}

}  // namespace helmcal::app

#pragma once
// The lab of a command that writes a run folder (run, play). The folder is made first, so that the
// lab lock can name it to a second command; when the lab cannot be opened (another command holds
// it, an instrument's config is wrong), a folder this command has just made is removed again, so
// a refused command leaves nothing behind. The drivers log to `log`, the run's campaign logger.
#include <spdlog/logger.h>

#include <memory>
#include <string>

#include "session/lab_session.hpp"

namespace helmcal::app {

std::unique_ptr<session::CoilSession> open_run_lab(const std::string& config_path, const std::string& command,
                                                   const std::string& run_dir, bool folder_made_here,
                                                   std::shared_ptr<spdlog::logger> log,
                                                   const std::string& origin_path = "");

}  // namespace helmcal::app

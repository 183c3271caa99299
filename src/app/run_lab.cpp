#include "app/run_lab.hpp"

#include <filesystem>

namespace helmcal::app {

std::unique_ptr<session::CoilSession> open_run_lab(const std::string& config_path, const std::string& command,
                                                   const std::string& run_dir, bool folder_made_here,
                                                   std::shared_ptr<spdlog::logger> log, const std::string& origin_path) {
  try {
    return std::make_unique<session::CoilSession>(config_path, session::LabUser{command, run_dir}, std::move(log),
                                                  origin_path);
  } catch (...) {
    if (folder_made_here) {
      std::error_code ec;  // it holds the copied inputs only; nothing was measured into it
      std::filesystem::remove_all(run_dir, ec);
    }
    throw;
  }
}

}  // namespace helmcal::app

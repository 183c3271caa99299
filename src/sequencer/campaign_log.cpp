#include "sequencer/campaign_log.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <filesystem>

#include "runfolder/file_names.hpp"
#include <vector>

namespace helmcal::sequencer {

std::shared_ptr<spdlog::logger> make_campaign_logger(const std::string& run_dir, bool console, RunObserver* observer) {
  std::vector<spdlog::sink_ptr> sinks;
  if (observer) sinks.push_back(std::make_shared<ObserverLogSink>(observer));
  sinks.push_back(
      std::make_shared<spdlog::sinks::basic_file_sink_mt>((std::filesystem::path(run_dir) / runfolder::kCampaignLogFileName).string()));
  if (console) {
    auto err = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    // Info and up on the console, terminal or not: per-point chatter (debug) would tear the live
    // bar on a terminal and bury the step messages in a pipe; campaign.log keeps all of it.
    err->set_level(spdlog::level::info);
    sinks.push_back(err);
  }
  auto log = std::make_shared<spdlog::logger>("campaign", sinks.begin(), sinks.end());
  log->set_level(spdlog::level::debug);
  log->flush_on(spdlog::level::info);
  return log;
}

std::shared_ptr<ObserverLogSink> observer_sink_of(const spdlog::logger& log) {
  for (const auto& s : log.sinks()) {
    if (auto o = std::dynamic_pointer_cast<ObserverLogSink>(s)) return o;
  }
  return nullptr;
}

}  // namespace helmcal::sequencer

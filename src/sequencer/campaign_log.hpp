#pragma once
// The run's logger: campaign.log in the run folder (everything, debug and up), stderr (info and
// up) and the live view (an ObserverLogSink, info and up). One per run: a command with a run
// folder makes it before it opens the lab and gives the same logger to the drivers and to the
// Engine (EngineOptions::log), so a driver's retry lands in campaign.log beside the step it
// happened in.
#include <spdlog/logger.h>

#include <memory>
#include <string>

#include "sequencer/observer_log_sink.hpp"
#include "sequencer/run_observer.hpp"

namespace helmcal::sequencer {

// `run_dir` must exist; campaign.log is appended to (a resume continues it). `observer` may be
// null; it is borrowed and must outlive every use of the logger.
std::shared_ptr<spdlog::logger> make_campaign_logger(const std::string& run_dir, bool console, RunObserver* observer);

// The logger's ObserverLogSink, or null: what the engine detaches when it drops an observer.
std::shared_ptr<ObserverLogSink> observer_sink_of(const spdlog::logger& log);

}  // namespace helmcal::sequencer

#pragma once
// An spdlog sink that hands each formatted line (info and up) to a RunObserver, so the live view
// shows the log tail that campaign.log has. The observer is borrowed and may be null.
#include <spdlog/sinks/base_sink.h>

#include <mutex>
#include <string>

#include "sequencer/run_observer.hpp"

namespace helmcal::sequencer {

class ObserverLogSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit ObserverLogSink(RunObserver* observer) : observer_(observer) { set_level(spdlog::level::info); }
  // Null stops the forwarding (the engine drops an observer that threw).
  void detach() {
    std::lock_guard<std::mutex> lock(mutex_);
    observer_ = nullptr;
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (!observer_) return;
    try {
      const spdlog::string_view_t level = spdlog::level::to_string_view(msg.level);
      observer_->on_log(std::string(level.data(), level.size()), std::string(msg.payload.data(), msg.payload.size()));
    } catch (...) {
      observer_ = nullptr;   // a log line must never fail the run; the engine logs the drop
    }
  }
  void flush_() override {}

 private:
  RunObserver* observer_;
};

}  // namespace helmcal::sequencer

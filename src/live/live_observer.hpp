#pragma once
// The engine's events as the live view's JSON events (docs/live.md lists them), published to a
// LiveServer. Runs on the sequencer's thread: it builds one small JSON object and hands it over.
#include "live/live_server.hpp"
#include "sequencer/run_observer.hpp"

namespace helmcal::live {

class LiveObserver : public sequencer::RunObserver {
 public:
  explicit LiveObserver(LiveServer& server) : server_(server) {}
  void on_state(const std::string& from, const std::string& to, const std::string& reason) override;
  void on_step(const sequencer::StepEvent& e) override;
  void on_point(const sequencer::PointEvent& e) override;
  void on_reading(const sequencer::ReadingEvent& e) override;
  void on_sweep_end(const sequencer::SweepEndEvent& e) override;
  void on_playback_update(const sequencer::PlaybackEvent& e) override;
  void on_earth_field(const hardware::Vec3& earth_field_ut, const hardware::Vec3& sigma_ut) override;
  void on_prompt(const std::string& kind, const std::string& text) override;
  void on_prompt_answered() override;
  void on_log(const std::string& level, const std::string& line) override;

 private:
  LiveServer& server_;
};

// The last event of a run: its outcome, and the report's address when report.html exists.
nlohmann::json done_event(const std::string& outcome, const std::string& reason, bool has_report);

}  // namespace helmcal::live

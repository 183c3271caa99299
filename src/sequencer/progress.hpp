#pragma once
// Progress for the operator: on a terminal, a bar with ETA for the sweep and the campaign and a
// live line (point, target, last reading); otherwise plain log lines every few seconds, so a log
// file or CI output is not flooded with carriage returns.
#include <spdlog/logger.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "hardware/units.hpp"

namespace helmcal::sequencer {

class Progress {
 public:
  using Clock = std::chrono::steady_clock;

  // `tty` draws the bar on `out` (stderr); otherwise lines go to `log`.
  Progress(bool tty, std::FILE* out, std::shared_ptr<spdlog::logger> log,
           std::chrono::milliseconds log_every = std::chrono::seconds(5));

  void begin_campaign(long total_points, long already_done);
  void begin_sweep(const std::string& name, long points, long already_done);
  void point_done(long point, const hardware::Vec3& target_ut, const hardware::Vec3& reading_ut);
  void end_sweep();

  // Estimated remaining time of the campaign from the rate measured so far.
  std::chrono::seconds campaign_eta() const;
  std::chrono::seconds sweep_eta() const;
  long campaign_done() const { return campaign_done_; }
  long campaign_total() const { return campaign_total_; }
  long sweep_done() const { return sweep_done_; }
  long sweep_total() const { return sweep_total_; }

 private:
  void draw();
  static std::string bar(long done, long total, int width);
  static std::string clock_text(std::chrono::seconds s);

  bool tty_;
  std::FILE* out_;
  std::shared_ptr<spdlog::logger> log_;
  std::chrono::milliseconds log_every_;
  Clock::time_point last_log_{};
  Clock::time_point campaign_start_{};
  long campaign_total_ = 0, campaign_done_ = 0, campaign_done_at_start_ = 0;
  std::string sweep_name_;
  long sweep_total_ = 0, sweep_done_ = 0, sweep_done_at_start_ = 0;
  Clock::time_point sweep_start_{};
  long last_point_ = -1;
  hardware::Vec3 last_target_ = hardware::Vec3::Zero(), last_reading_ = hardware::Vec3::Zero();
};

}  // namespace helmcal::sequencer

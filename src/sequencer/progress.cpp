#include "sequencer/progress.hpp"

#include <algorithm>

namespace helmcal::sequencer {

Progress::Progress(bool tty, std::FILE* out, std::shared_ptr<spdlog::logger> log, std::chrono::milliseconds log_every)
    : tty_(tty), out_(out), log_(std::move(log)), log_every_(log_every) {}

void Progress::begin_campaign(long total_points, long already_done) {
  campaign_total_ = total_points;
  campaign_done_ = campaign_done_at_start_ = already_done;
  campaign_start_ = Clock::now();
}

void Progress::begin_sweep(const std::string& name, long points, long already_done) {
  sweep_name_ = name;
  sweep_total_ = points;
  sweep_done_ = sweep_done_at_start_ = already_done;
  sweep_start_ = last_log_ = Clock::now();
}

namespace {
std::chrono::seconds eta(Progress::Clock::time_point start, long done_now, long total) {
  if (done_now <= 0 || total <= done_now) return std::chrono::seconds(0);
  const double elapsed = std::chrono::duration<double>(Progress::Clock::now() - start).count();
  return std::chrono::seconds(static_cast<long>(elapsed / done_now * (total - done_now) + 0.5));
}
}  // namespace

std::chrono::seconds Progress::campaign_eta() const {
  const long here = campaign_done_ - campaign_done_at_start_;
  return eta(campaign_start_, here, campaign_total_ - campaign_done_at_start_);
}

std::chrono::seconds Progress::sweep_eta() const {
  return eta(sweep_start_, sweep_done_ - sweep_done_at_start_, sweep_total_ - sweep_done_at_start_);
}

void Progress::point_done(long point, const hardware::Vec3& target_ut, const hardware::Vec3& reading_ut) {
  ++sweep_done_;
  ++campaign_done_;
  last_point_ = point;
  last_target_ = target_ut;
  last_reading_ = reading_ut;
  if (tty_) {
    draw();
    return;
  }
  const auto now = Clock::now();
  if (now - last_log_ >= log_every_ || sweep_done_ == sweep_total_) {
    last_log_ = now;
    if (log_) {
      log_->info("sweep {}: {}/{} points, ETA {}; campaign {}/{}, ETA {}", sweep_name_, sweep_done_, sweep_total_,
                 clock_text(eta(sweep_start_, sweep_done_ - sweep_done_at_start_, sweep_total_ - sweep_done_at_start_)),
                 campaign_done_, campaign_total_, clock_text(campaign_eta()));
    }
  }
}

void Progress::end_sweep() {
  if (tty_) std::fprintf(out_, "\n\n");
}

std::string Progress::bar(long done, long total, int width) {
  const int filled = total > 0 ? static_cast<int>(std::min(1.0, double(done) / double(total)) * width) : width;
  return "[" + std::string(filled, '#') + std::string(width - filled, '.') + "]";
}

std::string Progress::clock_text(std::chrono::seconds s) {
  const long t = s.count();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

void Progress::draw() {
  const auto sweep_eta =
      eta(sweep_start_, sweep_done_ - sweep_done_at_start_, sweep_total_ - sweep_done_at_start_);
  // Two lines redrawn in place: the bars, then the live point.
  std::fprintf(out_,
               "\r\033[K%s %s %ld/%ld ETA %s  campaign %s %ld/%ld ETA %s\n\033[K  point %ld target "
               "(%.2f, %.2f, %.2f) uT  last (%.2f, %.2f, %.2f) uT\033[A\r",
               sweep_name_.c_str(), bar(sweep_done_, sweep_total_, 20).c_str(), sweep_done_, sweep_total_,
               clock_text(sweep_eta).c_str(), bar(campaign_done_, campaign_total_, 20).c_str(), campaign_done_,
               campaign_total_, clock_text(campaign_eta()).c_str(), last_point_, last_target_(0), last_target_(1),
               last_target_(2), last_reading_(0), last_reading_(1), last_reading_(2));
  std::fflush(out_);
}

}  // namespace helmcal::sequencer

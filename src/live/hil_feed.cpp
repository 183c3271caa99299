#include "live/hil_feed.hpp"

#include "hardware/hardware_error.hpp"

namespace helmcal::live {

InstrumentFeed::InstrumentFeed(hardware::Magnetometer& device) : device_(device), thread_([this] { run(); }) {}

InstrumentFeed::~InstrumentFeed() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void InstrumentFeed::run() {
  while (!stop_.load()) {
    try {
      // A short timeout: the thread sees the stop within it.
      hardware::MagSample s = device_.read(std::chrono::milliseconds(200));
      const std::lock_guard lock(mutex_);
      samples_.push_back({next_++, std::move(s)});
      if (samples_.size() > kKept) samples_.pop_front();
      error_.clear();
    } catch (const std::exception& e) {
      const std::lock_guard lock(mutex_);
      error_ = e.what();
    }
  }
}

long InstrumentFeed::next_number() const {
  const std::lock_guard lock(mutex_);
  return next_;
}

std::vector<FeedSample> InstrumentFeed::take_after(long number) const {
  const std::lock_guard lock(mutex_);
  std::vector<FeedSample> out;
  for (auto it = samples_.rbegin(); it != samples_.rend() && it->number > number; ++it) out.push_back(*it);
  return {out.rbegin(), out.rend()};
}

std::optional<FeedSample> InstrumentFeed::latest() const {
  const std::lock_guard lock(mutex_);
  if (samples_.empty()) return std::nullopt;
  return samples_.back();
}

std::string InstrumentFeed::last_error() const {
  const std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace helmcal::live

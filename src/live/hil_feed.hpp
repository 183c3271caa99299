#pragma once
// One instrument read continuously on a thread of its own for `helmcal hil`, so that its samples
// are pushed to the client at the instrument's rate while the serving thread drives the supply.
// Samples are numbered; the serving thread takes those after the last it saw.
#include <atomic>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hardware/magnetometer.hpp"

namespace helmcal::live {

struct FeedSample {
  long number = 0;
  hardware::MagSample sample;
};

class InstrumentFeed {
 public:
  // Starts reading `device` (open, borrowed: it must outlive the feed).
  explicit InstrumentFeed(hardware::Magnetometer& device);
  ~InstrumentFeed();  // stops the thread
  InstrumentFeed(const InstrumentFeed&) = delete;
  InstrumentFeed& operator=(const InstrumentFeed&) = delete;

  // The number the next sample will get: take_after(next_number() - 1) returns only later ones.
  long next_number() const;
  // The samples numbered after `number`, oldest first (at most the last kKept).
  std::vector<FeedSample> take_after(long number) const;
  std::optional<FeedSample> latest() const;
  // The last read error ("" while it reads): a stalled or unplugged line.
  std::string last_error() const;

  static constexpr std::size_t kKept = 2000;

 private:
  void run();

  hardware::Magnetometer& device_;
  mutable std::mutex mutex_;
  std::deque<FeedSample> samples_;
  long next_ = 0;
  std::string error_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace helmcal::live

#include "common/clock.hpp"

#include <thread>

namespace helmcal {

namespace {

class RealClock final : public Clock {
 public:
  SteadyTime now() const override { return std::chrono::steady_clock::now(); }
  WallTime wall_now() const override { return std::chrono::system_clock::now(); }
  void sleep_until(SteadyTime t) override { std::this_thread::sleep_until(t); }
  bool wait_until(std::condition_variable& cv, std::unique_lock<std::mutex>& lock, SteadyTime deadline,
                  const std::function<bool()>& done) override {
    return cv.wait_until(lock, deadline, done);
  }
};

}  // namespace

Clock& real_clock() {
  static RealClock clock;
  return clock;
}

// The steady start is an arbitrary fixed point, not steady_clock::now(): nothing in a test may
// depend on how long the machine has been up.
ManualClock::ManualClock(WallTime wall_start) : steady_start_(std::chrono::hours(1)), wall_start_(wall_start) {}

Clock::SteadyTime ManualClock::now() const { return steady_start_ + elapsed(); }

Clock::WallTime ManualClock::wall_now() const {
  return wall_start_ + std::chrono::duration_cast<WallTime::duration>(elapsed());
}

void ManualClock::sleep_until(SteadyTime t) {
  // Time only moves forward, also when two threads sleep to different times.
  const Duration::rep target = (t - steady_start_).count();
  Duration::rep current = elapsed_ticks_.load();
  while (current < target && !elapsed_ticks_.compare_exchange_weak(current, target)) {
  }
}

bool ManualClock::wait_until(std::condition_variable& cv, std::unique_lock<std::mutex>& lock, SteadyTime deadline,
                             const std::function<bool()>& done) {
  while (!done()) {
    if (now() >= deadline) return false;
    cv.wait_for(lock, std::chrono::milliseconds(1));
  }
  return true;
}

void ManualClock::advance(Duration d) {
  if (d > Duration::zero()) elapsed_ticks_.fetch_add(d.count());
}

}  // namespace helmcal

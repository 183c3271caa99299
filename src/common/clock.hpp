#pragma once
// Time for everything that waits or stamps: the engine, the drivers and the simulated world take a
// Clock& (defaulting to real_clock()) instead of calling std::chrono and std::this_thread directly,
// so that a unit test can hand them a ManualClock and advance time instead of sleeping.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>

namespace helmcal {

class Clock {
 public:
  using SteadyTime = std::chrono::steady_clock::time_point;
  using WallTime = std::chrono::system_clock::time_point;
  using Duration = std::chrono::steady_clock::duration;

  virtual ~Clock() = default;

  // Monotonic time, for intervals and deadlines.
  virtual SteadyTime now() const = 0;
  // UTC wall time, for the time stamps written to files.
  virtual WallTime wall_now() const = 0;
  virtual void sleep_until(SteadyTime t) = 0;
  // Waits on `cv` (with `lock` held, as std::condition_variable::wait_until) until `done()` holds
  // or `deadline` passes. Returns done().
  virtual bool wait_until(std::condition_variable& cv, std::unique_lock<std::mutex>& lock, SteadyTime deadline,
                          const std::function<bool()>& done) = 0;

  void sleep_for(Duration d) { sleep_until(now() + d); }
  bool wait_for(std::condition_variable& cv, std::unique_lock<std::mutex>& lock, Duration d,
                const std::function<bool()>& done) {
    return wait_until(cv, lock, now() + d, done);
  }
};

// std::chrono::steady_clock, system_clock and real sleeps. One instance for the process.
Clock& real_clock();

// For tests: time stands still until advance() or a sleep moves it.
// - sleep_until(t) jumps to t at once: the sleeper is the code under test that drives time (the
//   engine's settle waits, a driver's ramp pacing), so a 10 s settle costs nothing.
// - wait_until() does not move time: it is how a background thread (the simulated supply's tick)
//   waits for time that someone else advances. It checks done() and the time every millisecond of
//   real time, since an advance() cannot notify a condition variable it does not know.
// Wall time moves with steady time, from a fixed start, so written stamps are reproducible.
class ManualClock final : public Clock {
 public:
  // 2026-01-01T00:00:00Z
  static constexpr std::chrono::seconds kDefaultWallStart{1767225600};

  explicit ManualClock(WallTime wall_start = WallTime(kDefaultWallStart));

  SteadyTime now() const override;
  WallTime wall_now() const override;
  void sleep_until(SteadyTime t) override;
  bool wait_until(std::condition_variable& cv, std::unique_lock<std::mutex>& lock, SteadyTime deadline,
                  const std::function<bool()>& done) override;

  void advance(Duration d);
  // How far time has moved since construction.
  Duration elapsed() const { return Duration(elapsed_ticks_.load()); }

 private:
  const SteadyTime steady_start_;
  const WallTime wall_start_;
  std::atomic<Duration::rep> elapsed_ticks_{0};
};

}  // namespace helmcal

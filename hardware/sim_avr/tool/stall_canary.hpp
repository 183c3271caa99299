// A stall canary for helmcal-flush-soak: a thread of the soak's own process that sleeps a short
// tick at a time on the same clock the soak times its reads by, and at each wake sends one byte
// through a pseudo-terminal of its own and waits for it to come out of the other end. It records
// every tick whose byte came out later than the tick was due, with the two parts of the delay:
// the wake itself (the scheduler ran none of the process's threads, or not this one) and the
// byte's way through the kernel's tty layer (the worker that moves a pty writer's bytes to its
// reader, the same worker the soak's line needs). On a machine shared with builds either part
// can take tens of milliseconds; a read that spans such a stall is slow because of the machine,
// not the line. The canary shares neither the serial backends nor the line layer nor the
// simulator, so a stall of the simulator's own thread alone is not the canary's to see: LateTicks
// below records those from the simulated sensor's own ticks.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

namespace helmcal::soak {

using Clock = std::chrono::steady_clock;

// One late tick: due at `due`, the canary ran at `woke`, its byte came out of the pty at `arrived`.
struct Stall {
  Clock::time_point due;
  Clock::time_point woke;
  Clock::time_point arrived;
};

// How long, within [from, to], the stalls cover: the summed overlap of the window with each stall
// from its due time to `end_of` it (the wake alone, or the byte's arrival).
inline Clock::duration overdue_within(const std::vector<Stall>& stalls, Clock::time_point from, Clock::time_point to,
                                      Clock::time_point Stall::*end_of = &Stall::arrived) {
  Clock::duration sum{};
  for (const Stall& s : stalls) {
    const auto a = std::max(from, s.due);
    const auto b = std::min(to, s.*end_of);
    if (b > a) sum += b - a;
  }
  return sum;
}

// A read slower than `limit` is the machine's when it would not have been slower without the
// time the canary was overdue within it.
inline bool slow_because_of_the_machine(double read_ms, double overdue_ms, double limit_ms) {
  return read_ms - overdue_ms <= limit_ms;
}

class StallCanary {
 public:
  using Millis = std::chrono::duration<double, std::milli>;

  // tick: how long each sleep asks for; record_over: a tick later than this is kept (the kernel's
  // timer slack, a wake-up and a byte through a pty take tens of microseconds, not a millisecond).
  StallCanary(std::chrono::microseconds tick, std::chrono::microseconds record_over)
      : tick_(tick), record_over_(record_over) {
    termios raw{};
    ::cfmakeraw(&raw);
    if (::openpty(&master_fd_, &slave_fd_, nullptr, &raw, nullptr) != 0) master_fd_ = slave_fd_ = -1;
    thread_ = std::thread([this] { run(); });
  }
  ~StallCanary() {
    stop_ = true;
    thread_.join();
    if (master_fd_ >= 0) ::close(master_fd_);
    if (slave_fd_ >= 0) ::close(slave_fd_);
  }
  StallCanary(const StallCanary&) = delete;
  StallCanary& operator=(const StallCanary&) = delete;

  bool has_pty() const { return master_fd_ >= 0; }

  // How long, within [from, to], the canary was overdue: to its byte's arrival (whole), or to its
  // wake only (the scheduler's part).
  Millis overdue_within(Clock::time_point from, Clock::time_point to) const {
    std::lock_guard lock(mutex_);
    return soak::overdue_within(stalls_, from, to);
  }
  Millis overdue_waking_within(Clock::time_point from, Clock::time_point to) const {
    std::lock_guard lock(mutex_);
    return soak::overdue_within(stalls_, from, to, &Stall::woke);
  }

  // The worst of the whole run: a wake's lateness, a byte's way through the pty; how many kept.
  Millis worst_wake() const { return worst([](const Stall& s) { return s.woke - s.due; }); }
  Millis worst_pty() const { return worst([](const Stall& s) { return s.arrived - s.woke; }); }
  std::size_t stalls() const {
    std::lock_guard lock(mutex_);
    return stalls_.size();
  }

 private:
  template <class F>
  Millis worst(F part) const {
    std::lock_guard lock(mutex_);
    Clock::duration w{};
    for (const Stall& s : stalls_) w = std::max(w, part(s));
    return w;
  }

  // Sends one byte into the pty and waits (up to a second) for it to come out.
  Clock::time_point through_the_pty() const {
    if (master_fd_ < 0) return Clock::now();
    const char byte = 'c';
    if (::write(master_fd_, &byte, 1) == 1) {
      pollfd p{slave_fd_, POLLIN, 0};
      char got[16];
      if (::poll(&p, 1, 1000) == 1) (void)!::read(slave_fd_, got, sizeof got);
    }
    return Clock::now();
  }

  void run() {
    while (!stop_) {
      const auto due = Clock::now() + tick_;
      std::this_thread::sleep_until(due);
      const auto woke = Clock::now();
      const auto arrived = through_the_pty();
      if (arrived - due > record_over_) {
        std::lock_guard lock(mutex_);
        stalls_.push_back({due, woke, arrived});
      }
    }
  }

  const std::chrono::microseconds tick_;
  const std::chrono::microseconds record_over_;
  int master_fd_ = -1;
  int slave_fd_ = -1;
  mutable std::mutex mutex_;
  std::vector<Stall> stalls_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The simulated sensor's own late ticks (PtyDevice::observe_ticks): a sample written late because
// the simulator's thread was not run when its tick was due. The canary cannot see those, since the
// scheduler may run its thread and not the simulator's; a read that such a tick made slow is the
// machine's as well.
class LateTicks {
 public:
  using Millis = std::chrono::duration<double, std::milli>;
  explicit LateTicks(std::chrono::microseconds record_over) : record_over_(record_over) {}

  // On the simulator's thread.
  void record(Clock::time_point due, Clock::time_point ran) {
    if (ran - due <= record_over_) return;
    std::lock_guard lock(mutex_);
    late_.push_back({due, ran, ran});
  }
  Millis overdue_within(Clock::time_point from, Clock::time_point to) const {
    std::lock_guard lock(mutex_);
    return soak::overdue_within(late_, from, to);
  }
  std::size_t count() const {
    std::lock_guard lock(mutex_);
    return late_.size();
  }
  Millis worst() const {
    std::lock_guard lock(mutex_);
    Clock::duration w{};
    for (const Stall& s : late_) w = std::max(w, s.woke - s.due);
    return w;
  }

 private:
  const std::chrono::microseconds record_over_;
  mutable std::mutex mutex_;
  std::vector<Stall> late_;
};

}  // namespace helmcal::soak

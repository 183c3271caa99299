#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include <fmt/format.h>

namespace helmcal::hardware {

// What is left of a steady-clock deadline, rounded up: a read given it never ends before the
// deadline (zero or less once it has passed).
inline std::chrono::milliseconds remaining_until(std::chrono::steady_clock::time_point deadline) {
  return std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
}

// The deadline of a wait for a stream's next sample, which does not count time this process was
// held up as the stream's silence.
//
// A wait that comes back long after its deadline means this process was not running (stopped by
// Ctrl-Z or SIGSTOP, a paused virtual machine, a machine starved for seconds). The device may have
// gone on sending meanwhile, but a simulated device in the same process was held up with the
// reader, and when both run again the reader finds its deadline passed before the simulator has
// written its next line: a flowing stream reported as "stream stalled". That is what stopping
// helmcal's process for 2.5 s during sample waits did, with the simulated lab in the same process
// (docs/reliability.md, "Flush and read"). So the first time the deadline is found passed by more
// than kHeldUp, the wait starts again with the whole timeout, once: a stream that is really silent
// is still reported, after at most twice its timeout and the time held up.
class SampleDeadline {
 public:
  using Steady = std::chrono::steady_clock;
  // Later than the scheduler wakes a waiting reader even on a loaded machine (the flush soak's
  // stall canary saw at most 39 ms beside full builds, docs/reliability.md), so a wait this late
  // past its deadline was held up, not merely woken late.
  static constexpr std::chrono::milliseconds kHeldUp{50};

  // `held_up_count`, when given, is incremented when the wait starts again (a driver's stats).
  explicit SampleDeadline(std::chrono::milliseconds timeout, std::uint64_t* held_up_count = nullptr)
      : timeout_(timeout), deadline_(Steady::now() + timeout), held_up_count_(held_up_count) {}

  // What is left, rounded up: zero or less once the deadline has passed for good.
  std::chrono::milliseconds remaining() {
    const auto now = Steady::now();
    if (held_up_.count() == 0 && now - deadline_ > kHeldUp) {
      held_up_ = std::chrono::duration_cast<std::chrono::milliseconds>(now - deadline_);
      deadline_ = now + timeout_;
      if (held_up_count_ != nullptr) ++*held_up_count_;
    }
    return std::chrono::ceil<std::chrono::milliseconds>(deadline_ - now);
  }

  // How far past the first deadline the process woke when it was held up; zero if it was not.
  std::chrono::milliseconds held_up() const { return held_up_; }

 private:
  std::chrono::milliseconds timeout_;
  Steady::time_point deadline_;
  std::chrono::milliseconds held_up_{0};
  std::uint64_t* held_up_count_;
};

// For a timeout's message: "" when the process was not held up, otherwise what happened, so that
// the operator is not sent to check a cable for what was this machine.
inline std::string held_up_note(const SampleDeadline& deadline) {
  if (deadline.held_up().count() == 0) return {};
  return fmt::format("; this process was held up, woke {:.2f} s past the deadline and waited the whole time again",
                     static_cast<double>(deadline.held_up().count()) / 1000.0);
}

}  // namespace helmcal::hardware

#include "app/stop_signal.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>

namespace helmcal::app {

static_assert(std::atomic<bool>::is_always_lock_free, "set in a signal handler");

StopSignal::StopSignal() : scope_(on_signal, this) {}

void StopSignal::on_signal(OperatorSignal, void* context) { static_cast<StopSignal*>(context)->stopped_.store(true); }

StopReason StopSignal::wait(std::optional<std::chrono::milliseconds> limit, bool watch_stdin) const {
  using Clock = std::chrono::steady_clock;
  const auto deadline = limit ? Clock::now() + *limit : Clock::time_point::max();
  bool stdin_open = watch_stdin;
  while (!requested()) {
    const auto now = Clock::now();
    if (now >= deadline) return StopReason::time;
    // Short slices: a signal that lands between the check and poll() is seen within 100 ms.
    int slice_ms = 100;
    if (limit) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count();
      slice_ms = static_cast<int>(std::min<long long>(left + 1, 100));
    }
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int rc = ::poll(stdin_open ? &p : nullptr, stdin_open ? 1 : 0, slice_ms);
    if (rc > 0 && stdin_open) {
      char c = 0;
      const ssize_t n = ::read(STDIN_FILENO, &c, 1);
      if (n <= 0) {
        // End of input (e.g. stdin from /dev/null): nobody will press Enter, so only a signal
        // or the time limit ends the wait from here on.
        stdin_open = false;
        continue;
      }
      if (c == '\n') return StopReason::enter;
    }
  }
  return StopReason::signal;
}

}  // namespace helmcal::app

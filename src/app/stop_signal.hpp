#pragma once
// SIGINT / SIGTERM for commands that hold until the operator stops them (simulate, field).
// While a StopSignal lives, the signals only set a flag; the previous handlers come back after.
#include <atomic>
#include <chrono>
#include <optional>

#include "common/signals.hpp"

namespace helmcal::app {

// Why StopSignal::wait returned.
enum class StopReason { signal, time, enter };

class StopSignal {
 public:
  StopSignal();

  bool requested() const { return stopped_.load(); }
  // Returns when a signal arrives, `limit` passes (if given), or (with watch_stdin) a line or
  // end-of-file comes on standard input.
  StopReason wait(std::optional<std::chrono::milliseconds> limit, bool watch_stdin) const;

 private:
  static void on_signal(OperatorSignal, void* context);

  std::atomic<bool> stopped_{false};
  SignalScope scope_;  // after stopped_: the handler may run as soon as it is installed
};

}  // namespace helmcal::app

#pragma once
// SIGINT / SIGTERM for commands that hold until the operator stops them (simulate, field).
// While a StopSignal lives, the signals only set a flag; the previous handlers come back after.
#include <chrono>
#include <optional>

namespace helmcal::app {

class StopSignal {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  bool requested() const;
  // Returns when a signal arrives, `limit` passes (if given), or (with watch_stdin) a line or
  // end-of-file comes on standard input. Returns the reason: "signal", "time", "enter".
  const char* wait(std::optional<std::chrono::milliseconds> limit, bool watch_stdin) const;
};

}  // namespace helmcal::app

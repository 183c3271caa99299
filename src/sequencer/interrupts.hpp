#pragma once
// Operator interrupts: Ctrl-C once asks for a pause at the next safe point, twice (or SIGTERM)
// asks for an abort. The signal handler only bumps atomics; the engine polls at safe points.
#include <atomic>

#include "common/signals.hpp"

namespace helmcal::sequencer {

class Interrupts {
 public:
  bool pause_requested() const { return pause_.load(); }
  bool abort_requested() const { return abort_.load(); }
  void request_pause() { pause_.store(true); }
  void request_abort() { abort_.store(true); }
  void clear_pause() { pause_.store(false); }
  // SIGINT semantics: first press pauses, the second aborts.
  void on_interrupt() {
    if (pause_.exchange(true)) abort_.store(true);
  }

 private:
  std::atomic<bool> pause_{false};
  std::atomic<bool> abort_{false};
};

// Routes SIGINT and SIGTERM to `target` while alive (through helmcal::SignalScope, which owns
// the handlers); restores the previous handlers after.
class SignalScope {
 public:
  explicit SignalScope(Interrupts& target);

 private:
  helmcal::SignalScope scope_;
};

}  // namespace helmcal::sequencer

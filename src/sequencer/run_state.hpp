#pragma once
// The run's states, changed in one place (StateMachine::to), so every change is checked, logged
// and journaled the same way.
#include <functional>
#include <string>
#include <string_view>

namespace helmcal::sequencer {

enum class RunState { idle, running, pausing, paused, aborting, done, failed, aborted };

std::string_view to_string(RunState s);
bool is_final(RunState s);

class StateMachine {
 public:
  using Listener = std::function<void(RunState from, RunState to, const std::string& reason)>;

  explicit StateMachine(Listener listener = {}) : listener_(std::move(listener)) {}

  RunState state() const { return state_; }
  const std::string& reason() const { return reason_; }

  // Throws std::logic_error for a transition the engine must never make (a bug, not an input).
  void to(RunState next, const std::string& reason = "");

 private:
  RunState state_ = RunState::idle;
  std::string reason_;
  Listener listener_;
};

}  // namespace helmcal::sequencer

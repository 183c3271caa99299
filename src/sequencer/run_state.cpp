#include "sequencer/run_state.hpp"

#include <stdexcept>

namespace helmcal::sequencer {

std::string_view to_string(RunState s) {
  switch (s) {
    case RunState::idle: return "idle";
    case RunState::running: return "running";
    case RunState::pausing: return "pausing";
    case RunState::paused: return "paused";
    case RunState::aborting: return "aborting";
    case RunState::done: return "done";
    case RunState::failed: return "failed";
    case RunState::aborted: return "aborted";
  }
  return "?";
}

bool is_final(RunState s) { return s == RunState::done || s == RunState::failed || s == RunState::aborted; }

namespace {
bool allowed(RunState from, RunState to) {
  using S = RunState;
  if (to == S::failed) return !is_final(from);  // anything can fail
  switch (from) {
    case S::idle: return to == S::running;
    case S::running: return to == S::pausing || to == S::aborting || to == S::done;
    case S::pausing: return to == S::paused || to == S::aborting;
    case S::paused: return to == S::running || to == S::aborting;
    case S::aborting: return to == S::aborted;
    default: return false;
  }
}
}  // namespace

void StateMachine::to(RunState next, const std::string& reason) {
  if (next == state_) return;
  if (!allowed(state_, next)) {
    throw std::logic_error("run state: " + std::string(to_string(state_)) + " -> " + std::string(to_string(next)) +
                           " is not a valid transition");
  }
  const RunState from = state_;
  state_ = next;
  if (!reason.empty() || is_final(next)) reason_ = reason;
  if (listener_) listener_(from, next, reason);
}

}  // namespace helmcal::sequencer

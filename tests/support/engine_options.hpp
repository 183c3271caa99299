#pragma once
// The engine's options as a test wants them: the run folder, the operator, the Ctrl-C state and
// the clock given, the log kept off stderr (a test's output is its assertions). A test sets
// anything else (resume, config text, hooks, observer) on what this returns.
#include <string>

#include "common/clock.hpp"
#include "sequencer/engine.hpp"
#include "sequencer/interrupts.hpp"
#include "sequencer/operator_io.hpp"

namespace helmcal::test_support {

inline sequencer::EngineOptions engine_options(const std::string& run_dir, sequencer::OperatorIo& operator_io,
                                               sequencer::Interrupts& interrupts, Clock& clock = real_clock()) {
  sequencer::EngineOptions o;
  o.run_dir = run_dir;
  o.operator_io = &operator_io;
  o.interrupts = &interrupts;
  o.clock = &clock;
  o.console_log = false;
  return o;
}

}  // namespace helmcal::test_support

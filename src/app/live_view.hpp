#pragma once
// The live view of a command that drives the coils (--live, docs/live.md): the server, the
// operator that answers from the terminal or the page, and the engine's observer. `run` and
// `play` share it. The token goes to the terminal only.
#include <memory>
#include <string>

#include "live/live_observer.hpp"
#include "live/live_operator.hpp"
#include "live/live_server.hpp"
#include "sequencer/interrupts.hpp"

namespace helmcal::app {

struct LiveView {
  std::unique_ptr<live::LiveOperator> op;
  std::unique_ptr<live::LiveServer> server;
  std::unique_ptr<live::LiveObserver> observer;

  // Binds HOST:PORT ("" = 127.0.0.1:0): done before the run folder exists, so a port in use
  // leaves nothing behind. Warns on stderr when the address is not loopback.
  LiveView(const std::string& address_text, bool yes, sequencer::Interrupts& interrupts);

  // The page sees the end (its outcome, and whether a report was written) before the process
  // goes; a stalled browser is waited for one second at most.
  void publish_done(const std::string& outcome, const std::string& reason, bool report_written);
};

}  // namespace helmcal::app

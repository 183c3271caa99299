#pragma once
// The operator of a run with a live view: the terminal's prompts, as ConsoleOperator asks them,
// answered from the terminal or from the page, whichever comes first; and the page's Pause,
// Resume and Abort, which do what Ctrl-C once, 'resume' and Ctrl-C twice do. The terminal is read
// by a thread of its own, so a prompt can be answered from the page while nobody types; when the
// terminal's input ends (a script, nohup) the prompt waits for the page instead of aborting.
#include <condition_variable>
#include <deque>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "live/live_server.hpp"
#include "sequencer/interrupts.hpp"
#include "sequencer/operator_io.hpp"

namespace helmcal::live {

class LiveOperator : public sequencer::OperatorIo {
 public:
  LiveOperator(std::istream& in, std::ostream& out, bool assume_yes, sequencer::Interrupts& interrupts);
  ~LiveOperator() override;

  bool confirm(const std::string& instruction) override;
  bool ask_resume(const std::string& where) override;
  void tell(const std::string& line) override;

  // From the page, on the server's thread; never waits. "pause", "resume", "abort", "confirm".
  ControlResult control(const std::string& action);

 private:
  enum class Asking { nothing, confirm, resume };
  struct Shared;   // what the terminal's reader thread shares with this (it may outlive us)

  bool wait_for_answer(Asking asking, const char* question, std::optional<bool> (*parse)(const std::string&));
  void start_reader();

  std::istream& in_;
  std::ostream& out_;
  bool assume_yes_;
  sequencer::Interrupts& interrupts_;
  std::shared_ptr<Shared> shared_;
};

}  // namespace helmcal::live

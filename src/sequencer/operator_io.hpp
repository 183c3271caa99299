#pragma once
// How the engine talks to the person at the bench: prompts that wait for confirmation, and the
// resume-or-abort question after a pause. The console version reads a line from its input (the
// terminal or stdin); `--yes` confirms prompts without asking, for unattended scripted runs.
#include <iosfwd>
#include <string>

namespace helmcal::sequencer {

class OperatorIo {
 public:
  virtual ~OperatorIo() = default;
  // Shows the instruction and waits. True once confirmed; false when the operator declines or the
  // input ends (the run then aborts safely).
  virtual bool confirm(const std::string& instruction) = 0;
  // After a pause: true to resume, false to abort.
  virtual bool ask_resume(const std::string& where) = 0;
  // A line for the operator that needs no answer.
  virtual void tell(const std::string& line) = 0;
};

class ConsoleOperator : public OperatorIo {
 public:
  ConsoleOperator(std::istream& in, std::ostream& out, bool assume_yes);
  bool confirm(const std::string& instruction) override;
  bool ask_resume(const std::string& where) override;
  void tell(const std::string& line) override;

 private:
  std::istream& in_;
  std::ostream& out_;
  bool assume_yes_;
};

}  // namespace helmcal::sequencer

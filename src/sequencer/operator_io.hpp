#pragma once
// How the engine talks to the person at the bench: prompts that wait for confirmation, and the
// resume-or-abort question after a pause. The console version reads a line from its input (the
// terminal or stdin); `--yes` confirms prompts without asking, for unattended scripted runs.
#include <iosfwd>
#include <optional>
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

// The console's words, shared with the live view's operator (src/live/live_operator.hpp), so
// both ask the same and understand the same answers.
inline constexpr const char* kConfirmQuestion = "    Press Enter (or type 'yes') when done, 'abort' to stop: ";
inline constexpr const char* kResumeQuestion = "    Type 'resume' (or r) to continue, 'abort' (or a) to stop: ";
std::string confirm_banner(const std::string& instruction);   // "\n>>> instruction\n"
std::string paused_banner(const std::string& where);
// true yes, false no, nullopt not an answer (ask again).
std::optional<bool> parse_confirm_answer(const std::string& line);
std::optional<bool> parse_resume_answer(const std::string& line);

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

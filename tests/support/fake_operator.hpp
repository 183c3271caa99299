#pragma once
// The person at the bench, stood in for by a script: each confirm prompt and each resume-or-abort
// question after a pause is answered from a list (then from a standing answer), and everything
// the engine said is kept for the test to check.
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "sequencer/operator_io.hpp"

namespace helmcal::test_support {

class FakeOperator : public sequencer::OperatorIo {
 public:
  bool confirm(const std::string& instruction) override {
    prompts.push_back(instruction);
    return next(confirm_answers, confirm_answer);
  }
  bool ask_resume(const std::string& where) override {
    pauses_at.push_back(where);
    ++pauses;
    if (on_pause) on_pause();
    return next(resume_answers, resume_answer);
  }
  void tell(const std::string& line) override { told.push_back(line); }

  // The answers, in order; once a list is used up, the standing answer after it.
  std::deque<bool> confirm_answers;
  bool confirm_answer = true;
  std::deque<bool> resume_answers;
  bool resume_answer = true;
  // Called at each pause before it is answered (a test changes the lab there).
  std::function<void()> on_pause;

  // What the engine asked and said.
  std::vector<std::string> prompts;    // each confirm's instruction
  std::vector<std::string> pauses_at;  // each pause's place
  int pauses = 0;
  std::vector<std::string> told;

 private:
  static bool next(std::deque<bool>& answers, bool standing) {
    if (answers.empty()) return standing;
    const bool a = answers.front();
    answers.pop_front();
    return a;
  }
};

}  // namespace helmcal::test_support

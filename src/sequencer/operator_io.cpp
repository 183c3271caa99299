#include "sequencer/operator_io.hpp"

#include <algorithm>
#include <cctype>
#include <istream>
#include <ostream>

namespace helmcal::sequencer {

namespace {
std::string lower_trimmed(std::string s) {
  s.erase(std::remove_if(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); }), s.end());
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
}  // namespace

std::string confirm_banner(const std::string& instruction) { return "\n>>> " + instruction + "\n"; }
std::string paused_banner(const std::string& where) {
  return "\n||| Paused " + where + ". Coils are at zero with outputs off.\n";
}

std::optional<bool> parse_confirm_answer(const std::string& line) {
  const std::string answer = lower_trimmed(line);
  if (answer.empty() || answer == "y" || answer == "yes") return true;
  if (answer == "abort" || answer == "a" || answer == "n" || answer == "no") return false;
  return std::nullopt;
}

std::optional<bool> parse_resume_answer(const std::string& line) {
  const std::string answer = lower_trimmed(line);
  if (answer == "resume" || answer == "r") return true;
  if (answer == "abort" || answer == "a") return false;
  return std::nullopt;
}

ConsoleOperator::ConsoleOperator(std::istream& in, std::ostream& out, bool assume_yes)
    : in_(in), out_(out), assume_yes_(assume_yes) {}

bool ConsoleOperator::confirm(const std::string& instruction) {
  out_ << confirm_banner(instruction);
  if (assume_yes_) {
    out_ << "    (confirmed by --yes)\n";
    return true;
  }
  for (;;) {
    out_ << kConfirmQuestion << std::flush;
    std::string line;
    if (!std::getline(in_, line)) return false;
    if (const auto answer = parse_confirm_answer(line)) return *answer;
  }
}

bool ConsoleOperator::ask_resume(const std::string& where) {
  out_ << paused_banner(where);
  for (;;) {
    out_ << kResumeQuestion << std::flush;
    std::string line;
    if (!std::getline(in_, line)) return false;
    if (const auto answer = parse_resume_answer(line)) return *answer;
  }
}

void ConsoleOperator::tell(const std::string& line) { out_ << line << "\n" << std::flush; }

}  // namespace helmcal::sequencer

#pragma once
// The helmcal executable run as an operator runs it: one subcommand in a shell, stdout and
// stderr together, its exit code. For the tests that run the app (HELMCAL_BINARY).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace helmcal::test_support {

struct AppOutcome {
  int exit_code = -1;  // -1: not started, or ended by a signal
  std::string output;
};

inline AppOutcome run_app(const std::string& subcommand, const std::string& args) {
  const std::string command = std::string(HELMCAL_BINARY) + " " + subcommand + " " + args + " 2>&1";
  AppOutcome o;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return o;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) o.output += buf.data();
  const int status = pclose(pipe);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

}  // namespace helmcal::test_support

#pragma once
// Runs the real helmcal executable (HELMCAL_BINARY) as a child process, as an operator would,
// with its stdout and stderr in one log file; for the bad-input corpus and the fault matrix.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>
#include "support/temp_dir.hpp"

namespace helmcal::reliability {

struct ExitStatus {
  int code = -1;    // exit code, or -1 when killed by a signal
  int signal = 0;   // the signal that ended it, or 0
};

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class Child {
 public:
  // Starts `args` (args[0] is the program) in `cwd`, output to `log`, stdin from /dev/null.
  Child(const std::vector<std::string>& args, const std::filesystem::path& cwd, const std::filesystem::path& log)
      : log_(log) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      // Own process group, so a signal sent to the test's group does not hit it by accident.
      ::setpgid(0, 0);
      const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int in = ::open("/dev/null", O_RDONLY);
      if (out < 0 || in < 0 || ::chdir(cwd.c_str()) != 0) ::_exit(126);
      ::dup2(in, 0);
      ::dup2(out, 1);
      ::dup2(out, 2);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) const { ::kill(pid_, sig); }
  std::string output() const { return read_text(log_); }

  // Waits up to `timeout`; on timeout kills the child and reports it as killed by SIGKILL with
  // timed_out() set, so a hang fails the test instead of hanging the suite.
  ExitStatus wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (true) {
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) break;
      if (std::chrono::steady_clock::now() > deadline) {
        timed_out_ = true;
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    reaped_ = true;
    ExitStatus s;
    if (WIFEXITED(status)) s.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) s.signal = WTERMSIG(status);
    return s;
  }
  bool timed_out() const { return timed_out_; }

  // True once the child has ended (it stays a zombie until wait() reaps it).
  bool exited() const {
    siginfo_t info{};
    return ::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid != 0;
  }

  // Polls the log until it contains `text` (or the child ends, or the timeout passes).
  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (output().find(text) != std::string::npos) return true;
      if (exited()) return output().find(text) != std::string::npos;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  bool timed_out_ = false;
};

struct RunResult {
  ExitStatus status;
  std::string output;
  bool timed_out = false;
};

// Runs helmcal with `args` in `cwd` to completion (bounded by `timeout`).
inline RunResult run_helmcal(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                             std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
  std::vector<std::string> argv{HELMCAL_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto log = cwd / ".helmcal-output.log";
  Child child(argv, cwd, log);
  RunResult r;
  r.status = child.wait(timeout);
  r.timed_out = child.timed_out();
  r.output = child.output();
  std::filesystem::remove(log);
  return r;
}

using test_support::TempDir;

// The non-empty lines of a sidecar *.expected file: message fragments that must all appear.
inline std::vector<std::string> expected_fragments(const std::filesystem::path& expect_file) {
  std::vector<std::string> lines;
  std::istringstream in(read_text(expect_file));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace helmcal::reliability

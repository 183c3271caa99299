#pragma once
// The one way a test runs another program: to completion (`run`, `run_shell`, `run_helmcal`,
// `run_app`), or in the background (`BackgroundProcess`) for a server or simulator the test
// talks to while it runs. Output goes to files, not pipes, so a chatty child never blocks on a
// full pipe and a test can read what it printed so far. Every wait is bounded: a hang fails the
// test instead of hanging the suite.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/temp_dir.hpp"
#include "tests/support/text_file.hpp"

namespace helmcal::test_support {

struct ExitStatus {
  int code = -1;   // exit code, or -1 when ended by a signal (or never started)
  int signal = 0;  // the signal that ended it, or 0
};

// A child process started at once: `args[0]` is the program (a path, not looked up in PATH), in
// `cwd`, stdout and stderr both to `log` (in the order written, as a terminal shows them), or
// stderr to `error_log` when one is given. Its stdin is `input` when given, else /dev/null.
// Killed (SIGKILL) when the handle goes out of scope before it was waited for.
class BackgroundProcess {
 public:
  BackgroundProcess(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                    const std::filesystem::path& log, std::optional<std::string> input = std::nullopt,
                    std::optional<std::filesystem::path> error_log = std::nullopt)
      : log_(log), error_log_(error_log) {
    if (args.empty()) throw std::invalid_argument("BackgroundProcess: no program");
    std::filesystem::path input_file = "/dev/null";
    if (input) {
      input_file = log.string() + ".stdin";
      write_text(input_file, *input);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      // Own process group: a signal sent to the test's group does not hit it by accident, and a
      // timed-out shell is killed with what it started.
      ::setpgid(0, 0);
      const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = error_log ? ::open(error_log->c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644) : out;
      const int in = ::open(input_file.c_str(), O_RDONLY);
      if (out < 0 || err < 0 || in < 0 || (!cwd.empty() && ::chdir(cwd.c_str()) != 0)) ::_exit(126);
      ::dup2(in, 0);
      ::dup2(out, 1);
      ::dup2(err, 2);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~BackgroundProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;

  pid_t pid() const { return pid_; }
  // To the process only, not its group: a guardian it started must outlive its SIGKILL.
  void signal(int sig) const { ::kill(pid_, sig); }
  // Ends it now (SIGKILL) and reaps it.
  ExitStatus kill() {
    if (!reaped_) ::kill(pid_, SIGKILL);
    return wait(std::chrono::seconds(5));
  }
  // Asks it to end (SIGTERM), waits up to `grace`, then kills it.
  ExitStatus stop(std::chrono::milliseconds grace = std::chrono::seconds(5)) {
    if (!reaped_) ::kill(pid_, SIGTERM);
    return wait(grace);
  }
  std::string output() const { return read_text(log_); }
  std::string error_output() const { return error_log_ ? read_text(*error_log_) : std::string(); }

  // Waits up to `timeout`; on timeout kills it and reports it killed by SIGKILL, with
  // timed_out() set. Waiting again returns the status it ended with.
  ExitStatus wait(std::chrono::milliseconds timeout) {
    if (reaped_) return status_;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int raw = 0;
    while (true) {
      const pid_t r = ::waitpid(pid_, &raw, WNOHANG);
      if (r == pid_) break;
      if (std::chrono::steady_clock::now() > deadline) {
        timed_out_ = true;
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &raw, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    reaped_ = true;
    if (WIFEXITED(raw)) status_.code = WEXITSTATUS(raw);
    if (WIFSIGNALED(raw)) status_.signal = WTERMSIG(raw);
    return status_;
  }
  bool timed_out() const { return timed_out_; }

  // True once it has ended (it stays a zombie until wait() reaps it).
  bool exited() const {
    if (reaped_) return true;
    siginfo_t info{};
    return ::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid != 0;
  }

  // Polls the log until it contains `text` (or the process ends, or the timeout passes).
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
  std::optional<std::filesystem::path> error_log_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  bool timed_out_ = false;
  ExitStatus status_;
};

// A program run to completion.
struct RunResult {
  ExitStatus status;
  int exit_code = -1;  // status.code: -1 when it ended by a signal or timed out
  bool timed_out = false;
  std::string output;  // stdout, and stderr too unless asked for apart
  std::string error;   // stderr when asked for apart (Command::separate_stderr)
};

struct Command {
  std::vector<std::string> args;        // args[0]: the program's path
  std::filesystem::path cwd;            // empty: the test's own
  std::optional<std::string> input;     // stdin; none: /dev/null
  // Bounds a hang below ctest's 300 s per test, so the test fails with what the program printed.
  std::chrono::milliseconds timeout = std::chrono::seconds(240);
  bool separate_stderr = false;
};

inline RunResult run(const Command& command) {
  TempDir scratch("run");
  const auto log = scratch.path() / "output";
  std::optional<std::filesystem::path> error_log;
  if (command.separate_stderr) error_log = scratch.path() / "error";
  BackgroundProcess child(command.args, command.cwd, log, command.input, error_log);
  RunResult r;
  r.status = child.wait(command.timeout);
  r.exit_code = r.status.code;
  r.timed_out = child.timed_out();
  // What a timed-out shell started (a `timeout 20 mbpoll`) goes with it.
  if (r.timed_out) ::kill(-child.pid(), SIGKILL);
  r.output = child.output();
  r.error = child.error_output();
  return r;
}

// `script` through /bin/sh (pipes, redirections, a command line as an operator types it).
inline RunResult run_shell(const std::string& script, std::optional<std::string> input = std::nullopt,
                           std::chrono::milliseconds timeout = std::chrono::seconds(240)) {
  Command c;
  c.args = {"/bin/sh", "-c", script};
  c.input = std::move(input);
  c.timeout = timeout;
  return run(c);
}

#ifdef HELMCAL_BINARY
// The helmcal executable with `args`, in `cwd`.
inline RunResult run_helmcal(const std::vector<std::string>& args, const std::filesystem::path& cwd = {},
                             std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
  Command c;
  c.args = {HELMCAL_BINARY};
  c.args.insert(c.args.end(), args.begin(), args.end());
  c.cwd = cwd;
  c.timeout = timeout;
  return run(c);
}

// One subcommand as an operator types it: `args` is a shell command line (quoting, redirections).
inline RunResult run_app(const std::string& subcommand, const std::string& args) {
  return run_shell(std::string(HELMCAL_BINARY) + " " + subcommand + " " + args);
}
#endif

}  // namespace helmcal::test_support

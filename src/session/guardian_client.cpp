#include "session/guardian_client.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include <fmt/format.h>
#include <spdlog/logger.h>

#include "hardware/hardware_error.hpp"

namespace helmcal::session {

namespace {

using namespace std::chrono_literals;

constexpr auto kReadyTimeout = 5s;
// A guardian left to act reconnects (10 s at most), ramps down and verifies: wait for it, so the
// lab lock is not released under it.
constexpr auto kActingTimeout = 30s;
constexpr int kMaxFd = 4096;
constexpr auto kSettle = 1s;  // for the readback to reach zero at a clean end  // descriptors closed in the child above 2, but the kept ones

std::string self_executable() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw hardware::HardwareError("guardian: cannot find the helmcal executable (/proc/self/exe)");
  return exe.string();
}

// Waits for the child to end, `limit` at most. True if it ended.
bool wait_for_exit(pid_t pid, std::chrono::steady_clock::duration limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (true) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno == ECHILD)) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
}

}  // namespace

Guardian::Guardian(const GuardianLaunch& launch) : log_(hardware::driver_log_or_default(launch.log)) {
  // Everything the child needs is prepared here: between fork and exec only async-signal-safe
  // calls are allowed (this process has threads).
  const std::string exe = self_executable();
  std::vector<std::string> args{exe, "guard", "--config", launch.config_path, "--log", launch.log_path,
                                "--parent", std::to_string(::getpid())};
  if (!launch.run_dir.empty()) {
    args.push_back("--run-dir");
    args.push_back(launch.run_dir);
  }
  if (!launch.config_origin.empty()) {
    args.push_back("--config-origin");
    args.push_back(launch.config_origin);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
    throw hardware::HardwareError(fmt::format("guardian: socketpair failed ({})", std::strerror(errno)));
  }
  const int devnull = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  std::array<bool, kMaxFd> keep{};
  for (int fd : launch.inherited_fds) {
    if (fd >= 0 && fd < kMaxFd) keep[static_cast<std::size_t>(fd)] = true;
  }

  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(sv[0]);
    ::close(sv[1]);
    if (devnull >= 0) ::close(devnull);
    throw hardware::HardwareError(fmt::format("guardian: fork failed ({})", std::strerror(errno)));
  }
  if (pid == 0) {
    // Its own session: no controlling terminal, so a hangup or Ctrl-C of ours never reaches it.
    ::setsid();
    ::dup2(sv[1], STDIN_FILENO);  // dup2 clears FD_CLOEXEC on the copy
    if (devnull >= 0) {
      ::dup2(devnull, STDOUT_FILENO);
      ::dup2(devnull, STDERR_FILENO);
    }
    for (int fd = 3; fd < kMaxFd; ++fd) {
      if (keep[static_cast<std::size_t>(fd)]) {
        ::fcntl(fd, F_SETFD, 0);  // the lab lock's descriptors cross exec
      } else {
        ::close(fd);
      }
    }
    sigset_t none;
    ::sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_IGN);
    ::signal(SIGHUP, SIG_IGN);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(sv[1]);
  if (devnull >= 0) ::close(devnull);
  pid_ = pid;
  fd_ = sv[0];

  // Its "ready" says it listens: only then may the outputs go on.
  std::string got;
  const auto deadline = std::chrono::steady_clock::now() + kReadyTimeout;
  while (got.find('\n') == std::string::npos) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd p{fd_, POLLIN, 0};
    if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
    char buf[64];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  if (got.rfind("ready", 0) != 0) {
    ::close(fd_);
    fd_ = -1;
    ::kill(pid_, SIGKILL);
    wait_for_exit(pid_, 2s);
    throw hardware::HardwareError(fmt::format(
        "guardian: `helmcal guard` did not start ({}); the outputs stay off. See {}, or set supply.guardian: "
        "never in the lab config to run without it (docs/reliability.md)",
        got.empty() ? "no answer within 5 s" : "it said '" + got + "'", launch.log_path));
  }
  log_->info("guardian started (pid {}), log {}", pid_, launch.log_path);
}

void Guardian::report(std::string_view line) noexcept {
  if (fd_ < 0) return;
  const std::string text = std::string(line) + "\n";
  // MSG_NOSIGNAL: a guardian that died must not take us with it by SIGPIPE.
  (void)::send(fd_, text.data(), text.size(), MSG_NOSIGNAL);
}

Guardian::~Guardian() {
  if (fd_ >= 0) {
    if (safe_) report("bye");
    ::close(fd_);  // without "bye" this is what the guardian acts on
  }
  if (pid_ > 0 && !wait_for_exit(pid_, safe_ ? std::chrono::steady_clock::duration(5s) : kActingTimeout)) {
    log_->warn("guardian (pid {}) still running; it ends by itself once the coils are safe", pid_);
  }
}

GuardedSupply::GuardedSupply(std::unique_ptr<hardware::CoilSupply> inner, GuardianLaunch launch)
    : inner_(std::move(inner)), launch_(std::move(launch)) {}

GuardedSupply::~GuardedSupply() {
  if (!guardian_) return;
  // A clean end: ramp down, check what the device says, close our link (the port is free for the
  // guardian if it must act), and only then tell the guardian whether to.
  bool safe = false;
  try {
    inner_->deactivate();
    // The coils' current decays for a few L/R times after the outputs go off: give it kSettle.
    const auto until = std::chrono::steady_clock::now() + kSettle;
    hardware::SupplyStatus s = inner_->status();
    auto is_safe = [&] {
      return !s.outputs_on && s.readback_a.cwiseAbs().maxCoeff() <= inner_->limits().readback_tolerance_a;
    };
    while (!is_safe() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(10ms);
      s = inner_->status();
    }
    safe = is_safe();
    guardian_->report(fmt::format("end: outputs {}, readback {:.4f} {:.4f} {:.4f} A", s.outputs_on ? "on" : "off",
                                  s.readback_a(0), s.readback_a(1), s.readback_a(2)));
  } catch (const std::exception& e) {
    guardian_->report(fmt::format("end: the supply did not answer ({})", e.what()));
  }
  inner_.reset();
  if (safe) guardian_->said_safe();
  guardian_.reset();
}

void GuardedSupply::activate() {
  if (!guardian_) guardian_ = std::make_unique<Guardian>(launch_);
  guardian_->report("activating");
  inner_->activate();
  guardian_->report("outputs on");
}

void GuardedSupply::deactivate() {
  inner_->deactivate();
  if (guardian_) guardian_->report("outputs off");
}

void GuardedSupply::report_currents(const hardware::Vec3& current_a) {
  if (guardian_) {
    guardian_->report(fmt::format("currents {:.4f} {:.4f} {:.4f} A", current_a(0), current_a(1), current_a(2)));
  }
}

void GuardedSupply::set_currents(const hardware::Vec3& current_a) {
  report_currents(current_a);
  inner_->set_currents(current_a);
}

hardware::CommandedCurrents GuardedSupply::command_currents(const hardware::Vec3& current_a) {
  report_currents(current_a);
  return inner_->command_currents(current_a);
}

}  // namespace helmcal::session

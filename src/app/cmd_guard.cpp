// `helmcal guard` (hidden from --help): the guardian process that src/session/guardian_client.cpp
// starts. It listens on stdin (a socket pair with its parent) and logs what the parent reports.
// "bye" ends it. End of file without "bye" means the parent died: it makes the coils safe
// (session/coils_made_safe.hpp) and records it in guardian.log and on the run's journal. SIGINT and SIGHUP are ignored; SIGTERM makes the coils safe, then ends.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>

#include <fmt/chrono.h>
#include <fmt/format.h>

#include "app/commands.hpp"
#include "common/durable_file.hpp"
#include "common/error.hpp"
#include "runfolder/file_names.hpp"
#include "session/coils_made_safe.hpp"
#include "runfolder/journal_records.hpp"

namespace helmcal::app {

namespace {

using namespace std::chrono_literals;

std::atomic<bool> g_terminate{false};
extern "C" void on_sigterm(int) { g_terminate.store(true); }

struct GuardArgs {
  std::string config;
  std::string config_origin;
  std::string log;
  std::string run_dir;
  long parent = 0;
};

std::string utc_now() {
  return fmt::format("{:%Y-%m-%dT%H:%M:%S}Z", fmt::gmtime(std::chrono::system_clock::to_time_t(
                                                  std::chrono::system_clock::now())));
}

class GuardLog {
 public:
  explicit GuardLog(std::string path) : path_(std::move(path)) {}
  // What the guardian does is on disk before its next step: the log is what the operator reads
  // after a crash. The parent's routine reports (one per point) are not synced: they survive any
  // process dying, and a power cut takes the coils' current with it anyway.
  void line(const std::string& text, bool synced = true) noexcept {
    try {
      AppendFile f(path_);
      const std::string entry = fmt::format("{} guard[{}] {}\n", utc_now(), ::getpid(), text);
      synced ? f.append_synced(entry) : f.append_unsynced(entry);
    } catch (...) {
    }
  }

 private:
  std::string path_;
};

void journal(const GuardArgs& a, const std::string& action, const std::string& detail, GuardLog& log) {
  if (a.run_dir.empty()) return;
  const auto path = std::filesystem::path(a.run_dir) / runfolder::kJournalFileName;
  if (!std::filesystem::exists(path)) return;
  try {
    AppendFile f(path.string());
    f.append_synced(runfolder::to_json(runfolder::GuardianRecord{action, detail, utc_now()}).dump() + "\n");
  } catch (const std::exception& e) {
    log.line(fmt::format("could not write the journal record: {}", e.what()));
  }
}

int run_guard(const GuardArgs& a) {
  ::signal(SIGINT, SIG_IGN);  // a closed terminal or a Ctrl-C meant for the parent must not stop us
  ::signal(SIGHUP, SIG_IGN);
  ::signal(SIGPIPE, SIG_IGN);
  struct sigaction term {};
  term.sa_handler = on_sigterm;  // no SA_RESTART: poll() returns at once
  ::sigaction(SIGTERM, &term, nullptr);

  GuardLog log(a.log);
  log.line(fmt::format("guarding the supply of {} for helmcal pid {}{}", a.config, a.parent,
                       a.run_dir.empty() ? std::string() : ", run folder " + a.run_dir));
  (void)!::write(STDIN_FILENO, "ready\n", 6);

  std::string buffer;
  std::string last_outputs = "off";
  std::string reason;
  while (reason.empty()) {
    if (g_terminate.load()) {
      reason = "SIGTERM";
      break;
    }
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int r = ::poll(&p, 1, 200);
    if (r <= 0) continue;  // timeout, or EINTR by SIGTERM: checked above
    char chunk[512];
    const ssize_t n = ::read(STDIN_FILENO, chunk, sizeof chunk);
    if (n <= 0) {
      reason = fmt::format("helmcal (pid {}) ended without a clean exit (outputs last reported {})", a.parent,
                           last_outputs);
      break;
    }
    buffer.append(chunk, static_cast<std::size_t>(n));
    for (std::size_t nl; (nl = buffer.find('\n')) != std::string::npos;) {
      const std::string line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      if (line == "bye") {
        log.line("helmcal ended cleanly with the coils verified safe; nothing to do");
        return kExitDone;
      }
      if (line == "outputs on") last_outputs = "on";
      if (line == "outputs off") last_outputs = "off";
      log.line("helmcal: " + line, false);
    }
  }

  log.line(reason + ": making the coils safe");
  std::string detail;
  bool ok = false;
  try {
    const session::SafeOutcome outcome =
        session::make_coils_safe(a.config, [&log](const std::string& line) { log.line(line); }, a.config_origin);
    ok = outcome.safe;
    detail = outcome.detail;
  } catch (const std::exception& e) {
    detail = e.what();
  }
  const std::string action = ok ? "made safe" : "FAILED to make safe";
  log.line(fmt::format("{}: {}", action, detail));
  journal(a, action, reason + "; " + detail, log);
  return ok ? kExitDone : kExitFailed;
}

}  // namespace

void add_guard_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<GuardArgs>();
  CLI::App* cmd = app.add_subcommand("guard", "the guardian process helmcal starts itself (docs/reliability.md)");
  cmd->group("");  // hidden: an operator never starts it
  cmd->add_option("--config", args->config, "lab config to reconnect with")->required();
  cmd->add_option("--config-origin", args->config_origin,
                  "the config --config is a copy of: its relative paths are looked for beside this one first");
  cmd->add_option("--log", args->log, "guardian.log to append to")->required();
  cmd->add_option("--run-dir", args->run_dir, "run folder whose journal gets the record");
  cmd->add_option("--parent", args->parent, "pid of the helmcal it guards");
  cmd->callback([&runner, args] { runner.run = [args] { return run_guard(*args); }; });
}

}  // namespace helmcal::app

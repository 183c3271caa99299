// `helmcal serve RUN_DIR [--live HOST:PORT]`: the live page for a run folder that another process
// is writing, or a finished one. Read-only: the page's controls belong to the run's own process
// (its --live view), so here they answer 409. Runs until Ctrl-C or SIGTERM.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "app/stop_signal.hpp"
#include "common/error.hpp"
#include "live/live_address.hpp"
#include "live/live_server.hpp"
#include "live/preview.hpp"
#include "live/run_follower.hpp"
#include "live/token.hpp"

namespace helmcal::app {

namespace {

struct ServeArgs {
  std::string run_dir;
  std::string live = live::kDefaultLiveAddress;
};

int serve(const ServeArgs& a) {
  const live::LiveAddress address = live::parse_live_address(a.live);
  if (!std::filesystem::is_directory(a.run_dir)) {
    throw InputError(fmt::format("serve {}: no such folder: give a run folder (runs/<date>-<name>)", a.run_dir));
  }
  live::ServerOptions so;
  so.host = address.host;
  so.port = address.port;
  so.token = live::make_token();
  so.run_dir = a.run_dir;
  live::LiveServer server(so);
  live::RunFollower follower(a.run_dir, server);
  if (!address.loopback) {
    std::cerr << fmt::format("helmcal: warning: the live view listens on {}:{}, not on loopback: anyone who can reach "
                             "this machine can watch the run\n", address.host, server.port());
  }
  std::cerr << "live view: " << server.url() << "\n"
            << "serving " << a.run_dir << " (read-only) until Ctrl-C\n" << std::flush;
  StopSignal stop;
  stop.wait(std::nullopt, false);
  return kExitDone;
}

}  // namespace

void add_serve_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "Serve the live view of a run folder: one another process is writing (it follows journal.jsonl,\n"
               "campaign.log and measurements.csv as they grow), or a finished one. Read-only; Ctrl-C stops.");
  cmd->add_option("run_dir", args->run_dir, "the run folder")->required();
  cmd->add_option("--live", args->live, "HOST:PORT to listen on (default 127.0.0.1:0, a free port)");
  cmd->callback([&runner, args] { runner.run = [args]() -> int { return serve(*args); }; });
}

}  // namespace helmcal::app

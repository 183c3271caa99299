// `helmcal hil [--config LAB] [--cage FILE] [--ambient MODE] --listen HOST:PORT [--out DIR] [--yes]`: hardware in
// the loop (docs/hil.md). Another program (an attitude simulator, flight software) commands the
// field over TCP and reads the sensor and the reference back. The lab is opened as `play` opens
// it (the lock, the guardian); the Earth-field estimate runs first through the engine (a procedure
// made on the spot: check, earth_field), or E_hat and K come from an unexpired cage.json; then the
// server takes one client at a time until Ctrl-C, SIGTERM or --clients / --wait-s. With a monitor
// and `--ambient cancel`, every set also takes out the monitor's filtered ambient change.
#include <unistd.h>

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "app/cage_input.hpp"
#include "app/commands.hpp"
#include "app/run_inputs.hpp"
#include "app/run_lab.hpp"
#include "common/error.hpp"
#include "live/hil_record.hpp"
#include "live/hil_server.hpp"
#include "live/hil_socket.hpp"
#include "live/token.hpp"
#include "runfolder/cage_age.hpp"
#include "runfolder/cage_file.hpp"
#include "runfolder/earth_field_file.hpp"
#include "sequencer/campaign_log.hpp"
#include "sequencer/engine.hpp"
#include "sequencer/hil_reach.hpp"
#include "sequencer/interrupts.hpp"
#include "sequencer/operator_io.hpp"
#include "sequencer/run_folder.hpp"
#include "sequencer/time_text.hpp"

namespace helmcal::app {
namespace {

struct HilArgs {
  std::optional<std::string> config;
  std::optional<std::string> cage;
  double max_age_h = 8.0;
  std::string listen;
  std::optional<std::string> out;
  bool yes = false;
  std::optional<long> clients;
  std::optional<double> wait_s;
  std::optional<std::string> ambient;  // the made procedure's ambient: (cancel, watch, off)
};

std::string procedure_text(const HilArgs& a) {
  std::error_code ec;
  const std::string made_by =
      a.cage ? fmt::format("# Made by `helmcal hil --cage`: E_hat and K from {}, then the clients.\n",
                           std::filesystem::absolute(*a.cage, ec).lexically_normal().string())
             : "# Made by `helmcal hil`: the Earth-field estimate with its defaults, then the clients.\n";
  const std::string ambient = a.ambient ? fmt::format("ambient: {}\n", *a.ambient) : "";
  return fmt::format("{}metadata:\n  name: hil\n{}\nsteps:\n  - check\n{}", made_by, ambient,
                     a.cage ? "" : "  - earth_field\n");
}

int run_hil(const HilArgs& a) {
  if (!(a.max_age_h > 0.0)) throw InputError(fmt::format("--max-age-h {}: give a positive number of hours", a.max_age_h));
  if (a.clients && *a.clients < 1) throw InputError(fmt::format("--clients {}: give 1 or more", *a.clients));
  if (a.wait_s && !(*a.wait_s >= 0.0)) throw InputError(fmt::format("--wait-s {}: give 0 or more seconds", *a.wait_s));
  // Everything checked before anything is opened: the lab, the cage file, the address.
  RunInputs in;
  in.procedure = sequencer::parse_procedure(procedure_text(a), "helmcal hil", a.cage.has_value());
  load_lab_inputs(in, a.config, "", "hil");
  if (a.ambient && *a.ambient != "off" && !in.config.monitor) {
    throw InputError(fmt::format("--ambient {} needs a monitor magnetometer, and {} has none: add its monitor: "
                                 "section (docs/lab-config.md), or leave --ambient out",
                                 *a.ambient, in.recorded_config_path()));
  }
  if (a.ambient && *a.ambient == "cancel" && a.cage) {
    throw InputError("--ambient cancel with --cage: the cage file holds no monitor baseline (E_m and K_m come from "
                     "the earth_field step's reversals): leave --cage out, so the estimate runs and measures them");
  }
  if (a.ambient && *a.ambient != "off" && in.config.monitor->is_reference) {
    throw InputError(fmt::format("--ambient {}: the monitor of {} is the reference magnetometer (monitor: use: "
                                 "reference), and hil reads the reference at the coil centre for every set, so it "
                                 "cannot watch the ambient field from the monitor's place: give the lab a separate "
                                 "monitor magnetometer (docs/ambient.md), or leave --ambient out",
                                 *a.ambient, in.recorded_config_path()));
  }
  sequencer::check_physics(in.procedure, lab_limits_reference_at_centre(in.config));
  std::optional<runfolder::CageFile> cage;
  if (a.cage) {
    cage = read_matching_cage(*a.cage, in.recorded_config_path(), in.config_text, "hil");
    const double age_h = runfolder::age_hours(cage->time, std::chrono::system_clock::now());
    if (age_h > a.max_age_h) {
      throw InputError(fmt::format("--cage {}: measured {} ({:.1f} h ago), older than --max-age-h {:g} h: the "
                                   "Earth field and K may have drifted since; run without --cage to measure them "
                                   "again, or give a larger --max-age-h",
                                   *a.cage, cage->time, age_h, a.max_age_h));
    }
  }
  const sequencer::CampaignFigures figures = campaign_figures(in.config);
  const double budget_hz = sequencer::hil::update_budget_hz(figures.supply);
  // Bound before the run folder exists, so a port in use leaves nothing behind.
  live::HilListener listener(live::parse_live_address(a.listen, "--listen"), "--listen " + a.listen);

  const std::string run_dir =
      sequencer::create_run_folder(a.out, "runs", in.procedure.metadata.name, std::chrono::system_clock::now());
  sequencer::copy_inputs(run_dir, in.procedure.text, in.config_text);
  const auto log = sequencer::make_campaign_logger(run_dir, true, nullptr);
  const auto lab = open_run_lab(in.config_path, "hil", run_dir, true, log, in.config_origin);

  sequencer::Interrupts interrupts;
  sequencer::SignalScope signals(interrupts);
  sequencer::ConsoleOperator console(std::cin, std::cerr, a.yes);
  const std::string token = live::make_token();
  // The terminal only: the token is kept out of campaign.log and the run folder.
  std::cerr << fmt::format(
                   "helmcal hil: {} -> {}\n  update budget {:.1f} per s (the supply's requests at its links' pace, "
                   "docs/hil.md); a client asking for more is refused\n  listening on {} (token {}); clients are "
                   "served once the Earth field is known\n",
                   lab->describe(), run_dir, budget_hz, listener.address(), token)
            << std::flush;

  sequencer::EngineOptions options;
  options.run_dir = run_dir;
  options.log = log;
  options.config_text = in.config_text;
  options.config_path = in.recorded_config_path();
  options.campaign_figures = figures;
  options.cage = cage;
  if (a.cage) options.cage_path = *a.cage;
  options.operator_io = &console;
  options.interrupts = &interrupts;
  options.tty_progress = ::isatty(STDERR_FILENO) == 1;
  sequencer::EngineLab engine_lab = lab->engine_lab();
  keep_reference_at_centre(engine_lab);
  sequencer::RunSummary summary;
  {
    sequencer::Engine engine(in.procedure, engine_lab, options);
    summary = engine.run();
  }
  if (summary.outcome != sequencer::RunState::done) {
    std::cerr << "helmcal hil: the Earth-field estimate " << sequencer::to_string(summary.outcome) << ": "
              << summary.reason << "; nothing served\n";
    return kExitFailed;
  }
  // E_hat and K: those of the cage file, or those the earth_field step just wrote.
  const runfolder::CageFile coils =
      cage ? *cage : runfolder::read_cage_file((std::filesystem::path(run_dir) / runfolder::CageFile::kFileName).string());

  // The monitor's baseline, from the earth_field step just run (a cage file has none).
  std::optional<sequencer::MonitorBaseline> monitor_baseline;
  if (!cage && engine_lab.monitor) {
    const runfolder::EarthFieldFile ef = runfolder::read_earth_field_file(
        (std::filesystem::path(run_dir) / runfolder::EarthFieldFile::kFileName).string());
    if (ef.monitor) monitor_baseline = sequencer::MonitorBaseline{ef.monitor->earth_field_ut, ef.monitor->coil_matrix_ut_per_a};
  }

  live::HilServeOptions serve;
  serve.token = token;
  serve.run_dir = run_dir;
  serve.budget_hz = budget_hz;
  serve.client_timeout_ms = in.config.hil.client_timeout_ms;
  serve.max_clients = a.clients;
  serve.wait_s = a.wait_s;
  serve.reach = {.coil_matrix_ut_per_a = coils.matrix_used_ut_per_a,
                 .earth_field_ut = coils.earth_field_ut,
                 .max_current_a = engine_lab.supply->limits().max_current_a,
                 .max_slew_a_per_s = engine_lab.supply->limits().max_slew_a_per_s};
  serve.ambient = {.policy = in.procedure.ambient,
                   .baseline = monitor_baseline,
                   .settle = std::chrono::milliseconds(in.config.hil.monitor_settle_ms)};
  serve.log = log.get();
  serve.interrupts = &interrupts;
  log->info("hil: serving on {}, E_hat ({:.3f}, {:.3f}, {:.3f}) uT, update budget {:.1f} per s, client timeout {} ms",
            listener.address(), coils.earth_field_ut(0), coils.earth_field_ut(1), coils.earth_field_ut(2), budget_hz,
            serve.client_timeout_ms);
  if (monitor_baseline) {
    log->info("hil: the monitor reads the ambient change d; ambient: {}{}", sequencer::to_string(serve.ambient.policy.mode),
              serve.ambient.policy.mode == sequencer::AmbientPolicy::Mode::cancel
                  ? fmt::format(" (every set takes out d through a {:g} s low-pass; samples within {} ms of a set passed "
                                "over)", serve.ambient.policy.filter_s, in.config.hil.monitor_settle_ms)
                  : std::string());
  }
  live::HilRecord record(run_dir, budget_hz, serve.client_timeout_ms, monitor_baseline.has_value());
  serve.on_set = [&](const live::HilSetEvent& e) { record.on_set(e); };
  serve.on_timeout = [&](long client, double t_s, double zero_after_s) { record.on_timeout(client, t_s, zero_after_s); };
  std::cerr << "helmcal hil: serving on " << listener.address() << "\n" << std::flush;
  live::HilOutcome outcome;
  try {
    outcome = live::serve_hil(listener, engine_lab, serve);
  } catch (const std::exception& e) {
    // hil.csv holds every set up to the failure; hil.json says where it ended.
    outcome.ended = std::string("failed: ") + e.what();
    record.finish(outcome, sequencer::iso_utc_now());
    throw;
  }
  const runfolder::HilFile figures_out = record.finish(outcome, sequencer::iso_utc_now());
  log->info("hil: {}; {} client(s), {} updates at {:.1f} per s, {} refused, {} timeout(s); latency p50 {:.2f} ms, p99 "
            "{:.2f} ms, to the reply p99 {:.2f} ms; {} settled set(s), at most {:.2f} ms; tracking (reference - field) "
            "{:.4f} uT rms over {} updates",
            outcome.ended, outcome.clients, outcome.updates, figures_out.rate_hz, outcome.refused, outcome.timeouts,
            figures_out.latency_p50_ms, figures_out.latency_p99_ms, figures_out.reply_p99_ms, figures_out.settled_sets,
            figures_out.settled_max_ms, figures_out.tracking_rms_norm_ut, figures_out.tracked);
  std::printf("\nhil %s: %s\n  clients %ld, updates %ld (%.1f per s), refused %ld, timeouts %ld\n"
              "  latency       p50 %.2f ms, p99 %.2f ms, max %.2f ms (set received -> supply's last write done)\n"
              "                p99 %.2f ms to the reply (the statuses read after the write)\n"
              "  settled sets  %ld, at most %.2f ms (a connection's first set and polarity reversals wait for the coils)\n"
              "  tracking      %.4f uT rms (reference - field asked, %ld updates)\n"
              "  results in    %s (hil.csv, hil.json)\n",
              run_dir.c_str(), outcome.ended.c_str(), outcome.clients, outcome.updates, figures_out.rate_hz,
              outcome.refused, outcome.timeouts, figures_out.latency_p50_ms, figures_out.latency_p99_ms,
              figures_out.latency_max_ms, figures_out.reply_p99_ms, figures_out.settled_sets, figures_out.settled_max_ms,
              figures_out.tracking_rms_norm_ut, figures_out.tracked, run_dir.c_str());
  return kExitDone;
}

}  // namespace

void add_hil_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<HilArgs>();
  CLI::App* cmd = app.add_subcommand(
      "hil", "Hardware in the loop: serve the cage to another program over TCP (docs/hil.md). It sets fields\n"
             "(uT, fixture frame), each checked against the supply first, and reads the sensor and the\n"
             "reference back as they sample. Runs the earth_field step first (or takes E_hat and K from\n"
             "--cage FILE); a client silent for hil.client_timeout_ms gets the coils ramped to zero.");
  cmd->add_option("--config", args->config, "lab config (default: the built-in simulated lab)");
  cmd->add_option("--cage", args->cage, "use this cage.json (from an earlier run's earth_field step) instead of "
                                        "measuring E_hat and K again; refused if measured on another lab config");
  cmd->add_option("--max-age-h", args->max_age_h, "with --cage: refuse a file older than this (hours)")
      ->capture_default_str();
  cmd->add_option("--listen", args->listen, "HOST:PORT to serve on (port 0: a free one; it is printed)")->required();
  cmd->add_option("--out", args->out, "run folder to create (default: runs/<YYYYmmdd-HHMMSS>-hil)");
  cmd->add_flag("--yes", args->yes, "confirm operator prompts without asking");
  cmd->add_option("--clients", args->clients, "end after this many clients have come and gone (default: serve until "
                                              "Ctrl-C or SIGTERM)");
  cmd->add_option("--ambient", args->ambient,
                  "with a monitor magnetometer: cancel (every set also takes out the ambient change it measures), "
                  "watch (the default: recorded, and said in the log when beyond the threshold) or off (docs/ambient.md)")
      ->check(CLI::IsMember({"cancel", "watch", "off"}));
  cmd->add_option("--wait-s", args->wait_s, "end when no client connects within this many seconds (default: wait "
                                            "for ever)");
  cmd->callback([&runner, args] { runner.run = [args]() -> int { return run_hil(*args); }; });
}

}  // namespace helmcal::app

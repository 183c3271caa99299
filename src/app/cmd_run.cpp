// `helmcal run PROCEDURE [--config FILE] [--out DIR] [--yes]`, or `helmcal run --resume DIR`: one
// calibration campaign. Everything is validated before any hardware is touched; without --config
// the built-in simulated lab runs in this process (still over loopback Modbus TCP and ptys). A
// resume takes the procedure and the lab config from the run folder's copies unless given.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "app/live_view.hpp"
#include "app/run_inputs.hpp"
#include "app/run_lab.hpp"
#include "common/error.hpp"
#include "live/resumed_coverage.hpp"
#include "report/run_report.hpp"
#include "sequencer/campaign_log.hpp"
#include "runfolder/calibration_file.hpp"
#include "runfolder/file_names.hpp"
#include "runfolder/measurements_file.hpp"
#include "sequencer/engine.hpp"
#include "sequencer/interrupts.hpp"
#include "sequencer/operator_io.hpp"
#include "sequencer/run_folder.hpp"

namespace helmcal::app {

namespace {

struct RunArgs {
  std::optional<std::string> procedure;
  std::optional<std::string> config;
  std::optional<std::string> out;
  std::optional<std::string> resume;
  bool yes = false;
  std::optional<std::string> live;   // HOST:PORT; "" = the default
};

void print_results(const sequencer::RunSummary& s) {
  std::printf("\nrun %s: %s%s%s\n", s.run_dir.c_str(), std::string(sequencer::to_string(s.outcome)).c_str(),
              s.reason.empty() ? "" : ": ", s.reason.c_str());
  if (s.earth_field) {
    const auto& e = *s.earth_field;
    std::printf("  Earth field   (%.3f, %.3f, %.3f) +- (%.3f, %.3f, %.3f) uT, |E| %.3f uT\n", e.earth_field_ut(0),
                e.earth_field_ut(1), e.earth_field_ut(2), e.earth_field_sigma_ut(0), e.earth_field_sigma_ut(1),
                e.earth_field_sigma_ut(2), e.earth_field_ut.norm());
  }
  if (s.max_verification_error_ut) {
    std::printf("  field error   %.3f uT at most over the verification vectors\n", *s.max_verification_error_ut);
  }
  if (s.calibration) {
    const auto& c = *s.calibration;
    std::printf("  before        p-p %.3f uT, std %.3f uT\n", c.before.pp_ut, c.before.std_ut);
    std::printf("  after         p-p %.3f uT, std %.3f uT (noise floor %.3f uT)\n", c.after.pp_ut, c.after.std_ut,
                c.noise_floor_ut);
    std::printf("  verdict       %s\n", c.verdict.accepted ? "accepted" : "REJECTED");
    for (const auto& r : c.verdict.reasons) std::printf("                %s\n", r.c_str());
  }
  if (s.sweep_timing.points > 0) std::printf("  sweeps        %s\n", s.sweep_timing.describe().c_str());
  // Only what the folder has: a run that stopped before its calibrate step has no calibration.json,
  // and one that failed has no report until `helmcal report` is run.
  std::string files;
  for (const char* name : {runfolder::kReportFileName, runfolder::CalibrationFile::kFileName,
                           runfolder::MeasurementsFile::kFileName}) {
    if (!std::filesystem::exists(std::filesystem::path(s.run_dir) / name)) continue;
    files += (files.empty() ? "" : ", ") + std::string(name);
  }
  std::printf("  results in    %s%s\n", s.run_dir.c_str(), files.empty() ? "" : (" (" + files + ")").c_str());
}

int run_campaign(const RunArgs& a) {
  // 1. Everything the operator could have got wrong, before anything is opened.
  const RunInputs in = a.resume ? load_and_validate_resume(*a.resume, a.procedure, a.config)
                               : load_and_validate(*a.procedure, a.config);
  sequencer::Interrupts interrupts;
  // Bound before the run folder exists, so a port in use leaves nothing behind.
  std::optional<LiveView> view;
  if (a.live) view.emplace(*a.live, a.yes, interrupts);
  std::string run_dir;
  if (a.resume) {
    sequencer::check_resumable(*a.resume, in.procedure, in.config_text);
    run_dir = *a.resume;
  } else {
    run_dir = sequencer::create_run_folder(a.out, "runs", in.procedure.metadata.name, std::chrono::system_clock::now());
    sequencer::copy_inputs(run_dir, in.procedure.text, in.config_text);
  }

  // 2. The lab (started here when simulated), locked for this campaign (a second command on it
  // is refused before it opens any instrument), with its guardian, and the engine.
  // One logger for the run, made before the lab: the drivers' retries and the engine's steps go to
  // the same campaign.log (and the live view), in the order they happened.
  const auto log = sequencer::make_campaign_logger(run_dir, true, view ? view->observer.get() : nullptr);
  const auto lab = open_run_lab(in.config_path, "run", run_dir, !a.resume, log, in.config_origin);
  sequencer::EngineLab engine_lab = lab->engine_lab();

  sequencer::SignalScope signals(interrupts);
  sequencer::ConsoleOperator console(std::cin, std::cerr, a.yes);
  sequencer::EngineOptions options;
  options.run_dir = run_dir;
  options.log = log;
  options.resume = a.resume.has_value();
  options.config_text = in.config_text;
  options.config_path = in.recorded_config_path();
  options.operator_io = &console;
  options.interrupts = &interrupts;
  options.tty_progress = ::isatty(STDERR_FILENO) == 1;
  options.campaign_figures = campaign_figures(in.config);
  options.sensor_placements = sensor_placements(in.config, in.procedure);
  options.coil_geometry = coil_geometry_text(in.config);
  std::cerr << "helmcal run: " << in.procedure.metadata.name << " on " << lab->describe() << " -> " << run_dir
            << "\n";
  if (view) {
    options.operator_io = view->op.get();
    options.observer = view->observer.get();
    view->server->publish({{"type", "state"}, {"run_dir", run_dir}});
    // A resumed run's engine reports only the points it measures: the map starts from the file.
    if (a.resume) view->server->publish(live::resumed_coverage_event(run_dir));
    // The terminal only: the token is kept out of campaign.log and the run folder.
    std::cerr << "live view: " << view->server->url() << "\n" << std::flush;
  }
  // The estimate is of the whole procedure; a resume measures only what is not on disk, so it
  // says so rather than show an actual time far under the prediction as if the lab were fast.
  const std::string predicted =
      predicted_text(in.procedure, in.config) +
      (a.resume ? "; that is the whole campaign, and a resume measures only what is not on disk" : "");
  std::cerr << "helmcal run: campaign time " << predicted << "\n";

  sequencer::RunSummary summary;
  const auto started = std::chrono::steady_clock::now();
  {
    sequencer::Engine engine(in.procedure, engine_lab, options);
    summary = engine.run();
  }
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (summary.outcome == sequencer::RunState::done) {
    try {
      report::write_run_report(run_dir);
    } catch (const std::exception& e) {
      std::cerr << "helmcal: the report could not be written (" << e.what() << "); run `helmcal report " << run_dir
                << "` to retry\n";
    }
  }
  if (view) {
    view->publish_done(std::string(sequencer::to_string(summary.outcome)), summary.reason,
                       std::filesystem::exists(std::filesystem::path(run_dir) / runfolder::kReportFileName));
  }
  print_results(summary);
  std::printf("  campaign time %s, %s\n", sequencer::duration_text(took_s).c_str(), predicted.c_str());
  if (summary.outcome != sequencer::RunState::done) {
    // The folder holds what the run started with: its name is all a resume needs.
    std::cerr << "helmcal: the run " << sequencer::to_string(summary.outcome)
              << "; continue it with `helmcal run --resume " << run_dir << "`\n";
    return kExitFailed;
  }
  return kExitDone;
}

}  // namespace

void add_run_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run a calibration campaign from a procedure file (procedures/*.yaml) and write a run folder.\n"
             "Without --config the built-in simulated lab runs in this process (a dry run).\n"
             "Ctrl-C once pauses at the next safe point (outputs off); twice, or SIGTERM, aborts.");
  cmd->add_option("procedure", args->procedure,
                  "procedure YAML file (with --resume: default the run folder's copy, procedure.yaml)");
  cmd->add_option("--config", args->config,
                  "lab config (default: the built-in simulated lab; with --resume: the config the run started with)");
  cmd->add_option("--out", args->out, "run folder to create (default: runs/<YYYYmmdd-HHMMSS>-<name>)");
  cmd->add_option("--resume", args->resume,
                  "continue the run in this folder from its first incomplete point (alone: with the procedure and "
                  "the lab config it started with; given, they must be the same)");
  cmd->add_flag("--yes", args->yes, "confirm operator prompts without asking (unattended scripted runs)");
  cmd->add_option("--live", args->live,
                  "serve a live view of the run in the browser at HOST:PORT (without a value 127.0.0.1:0, a free "
                  "port); prints the page's address with its control token")
      ->expected(0, 1);
  cmd->callback([&runner, args] {
    if (args->out && args->resume) throw CLI::ValidationError("--out and --resume", "give one of them, not both");
    if (!args->procedure && !args->resume) {
      throw CLI::ValidationError("procedure", "give the procedure file, or --resume DIR to continue a run");
    }
    runner.run = [args]() -> int { return run_campaign(*args); };
  });
}

}  // namespace helmcal::app

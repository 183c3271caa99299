// `helmcal play PROFILE.csv [--config LAB] [--cage FILE] [--calibration FILE] [--speed X] [--loop N]
// [--out DIR | --resume DIR] [--yes]`, or `helmcal play --resume DIR`:
// a field profile through the coils, recorded. It runs a procedure made on the spot (check,
// earth_field with its defaults, playback) through the same engine as `helmcal run`, so pause,
// abort, faults and resume behave as in sweeps; the procedure, the lab config and the profile are
// copied into the run folder, and a resume given only the folder plays from those copies.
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
#include "app/live_view.hpp"
#include "app/run_inputs.hpp"
#include "app/run_lab.hpp"
#include "app/resume_inputs.hpp"
#include "common/durable_file.hpp"
#include "common/error.hpp"
#include "hardware/sim/simulated_lab.hpp"
#include "sequencer/campaign_log.hpp"
#include "sequencer/engine.hpp"
#include "sequencer/interrupts.hpp"
#include "sequencer/operator_io.hpp"
#include "runfolder/cage_file.hpp"
#include "runfolder/file_names.hpp"
#include "sequencer/journal.hpp"
#include "sequencer/run_folder.hpp"
#include "session/lab_source.hpp"

namespace helmcal::app {
namespace {

struct PlayArgs {
  std::string profile;
  std::optional<std::string> config;
  double speed = 1.0;
  int loop = 1;
  std::optional<std::string> out;
  std::optional<std::string> resume;
  bool yes = false;
  std::optional<std::string> cage;       // a cage.json instead of the earth_field step
  std::optional<double> max_age_h;       // the playback step's max_age_h
  std::optional<std::string> calibration;  // a calibration.json to check in the loop
  std::optional<std::string> live;         // HOST:PORT; "" = the default
};

// Letters, digits and -_. only, as metadata.name requires.
std::string run_name(const std::string& profile) {
  std::string stem = std::filesystem::path(profile).stem().string();
  for (char& c : stem) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '-';
  }
  return "play-" + (stem.empty() ? std::string("profile") : stem);
}

std::string procedure_text(const PlayArgs& a) {
  std::error_code ec;
  const auto absolute = [&](const std::string& p) { return std::filesystem::absolute(p, ec).lexically_normal().string(); };
  std::string step_keys = fmt::format("      speed: {}\n      loop: {}\n", a.speed, a.loop);
  if (a.max_age_h) step_keys += fmt::format("      max_age_h: {}\n", *a.max_age_h);
  if (a.calibration) step_keys += fmt::format("      calibration: \"{}\"\n", absolute(*a.calibration));
  // With --cage the engine is seeded from the file, so there is no earth_field step.
  const std::string made_by =
      a.cage ? fmt::format("# Made by `helmcal play --cage`: E_hat and K from {}, then the profile.\n", absolute(*a.cage))
             : "# Made by `helmcal play`: the Earth-field estimate with its defaults, then the profile.\n";
  return fmt::format("{}metadata:\n  name: {}\n\nsteps:\n  - check\n{}  - playback:\n      profile: \"{}\"\n{}", made_by,
                     run_name(a.profile), a.cage ? "" : "  - earth_field\n", absolute(a.profile), step_keys);
}

constexpr const char* kCageMadeBy = "# Made by `helmcal play --cage`: E_hat and K from ";
constexpr const char* kCageMadeByEnd = ", then the profile.";

// The cage file a play procedure was made with (its first line, written by procedure_text).
std::optional<std::string> cage_named_in(const std::string& procedure_text) {
  const std::string first = procedure_text.substr(0, procedure_text.find('\n'));
  const std::string start = kCageMadeBy;
  const std::string end = kCageMadeByEnd;
  if (first.rfind(start, 0) != 0 || first.size() < start.size() + end.size() ||
      first.compare(first.size() - end.size(), end.size(), end) != 0) {
    return std::nullopt;
  }
  return first.substr(start.size(), first.size() - start.size() - end.size());
}

// A resume given only the folder plays the profile the run started with: the original while it
// is unchanged (the run's files keep naming it), else the folder's copy.
void play_profile_from_copy(sequencer::Procedure& procedure, const std::string& run_dir) {
  const std::string copy = (std::filesystem::path(run_dir) / runfolder::kPlaybackProfileFileName).string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(copy, ec)) return;  // a run from before profiles were copied
  const std::string copied = sequencer::read_text_file(copy, "profile copy");
  for (auto& step : procedure.steps) {
    if (auto* s = std::get_if<sequencer::PlaybackStep>(&step.body)) {
      if (!std::filesystem::is_regular_file(s->profile, ec) || sequencer::read_text_file(s->profile, "profile") != copied) {
        s->profile = copy;
      }
    }
  }
}

// A profile given to a resume must be the one the run started with (its copy), as the procedure
// and the lab config must.
void check_profile_matches_copy(const std::string& profile, const std::string& run_dir) {
  const std::string copy = (std::filesystem::path(run_dir) / runfolder::kPlaybackProfileFileName).string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(copy, ec)) return;
  if (sequencer::read_text_file(profile, "profile") != sequencer::read_text_file(copy, "profile copy")) {
    throw InputError("--resume " + run_dir + ": the profile " + profile +
                     " differs from the one this playback started with (" + copy +
                     "): resume with that profile (or with the folder alone), or start a new run");
  }
}

int run_play(const PlayArgs& a) {
  if (a.max_age_h && !(*a.max_age_h > 0.0)) throw InputError(fmt::format("--max-age-h {}: give a positive number of hours", *a.max_age_h));
  if (!(a.speed > 0.0)) throw InputError(fmt::format("--speed {}: give a positive factor", a.speed));
  if (a.loop < 1) throw InputError(fmt::format("--loop {}: give 1 or more", a.loop));
  // Everything checked before anything is opened: the procedure, the lab, the whole profile.
  RunInputs in;
  std::optional<std::string> cage_path = a.cage;
  std::string profile = a.profile;
  if (a.resume && a.profile.empty()) {
    // The folder alone: the procedure it started with, which holds the profile, the speed, the
    // loops, the calibration and the cage file.
    const RunFolderCopies copies = read_run_folder_copies(*a.resume, "play");
    if (!cage_path) cage_path = cage_named_in(sequencer::read_text_file(copies.procedure_copy, "procedure copy"));
    in.procedure = procedure_from_copy(copies, cage_path.has_value());
    play_profile_from_copy(in.procedure, *a.resume);
    for (const auto& step : in.procedure.steps) {
      if (const auto* s = std::get_if<sequencer::PlaybackStep>(&step.body)) profile = s->profile;
    }
  } else {
    in.procedure = sequencer::parse_procedure(procedure_text(a), "helmcal play " + a.profile, a.cage.has_value());
    if (a.resume) check_profile_matches_copy(a.profile, *a.resume);
  }
  load_lab_inputs(in, a.config, a.resume ? *a.resume : std::string(), "play");
  sequencer::check_physics(in.procedure, lab_limits_reference_at_centre(in.config));
  std::optional<runfolder::CageFile> cage;
  if (cage_path) cage = read_matching_cage(*cage_path, in.recorded_config_path(), in.config_text, "play");

  // Bound before the run folder exists, so a port in use leaves nothing behind.
  sequencer::Interrupts interrupts;
  std::optional<LiveView> view;
  if (a.live) view.emplace(*a.live, a.yes, interrupts);
  std::string run_dir;
  if (a.resume) {
    sequencer::check_resumable(*a.resume, in.procedure, in.config_text);
    run_dir = *a.resume;
  } else {
    run_dir = sequencer::create_run_folder(a.out, "runs", in.procedure.metadata.name, std::chrono::system_clock::now());
    sequencer::copy_inputs(run_dir, in.procedure.text, in.config_text);
    // The profile too: a resume from the folder alone plays what this run started with, even once
    // the original has been edited or moved.
    write_file_atomically((std::filesystem::path(run_dir) / runfolder::kPlaybackProfileFileName).string(),
                          sequencer::read_text_file(a.profile, "profile"));
  }

  // The lab, locked for this playback (a campaign or a second playback on it is refused before it
  // opens any instrument), with its guardian when the supply has no watchdog: as `run` has it.
  // One logger for the run, made before the lab: the drivers' retries and the engine's steps go to
  // the same campaign.log (and the live view), in the order they happened.
  const auto log = sequencer::make_campaign_logger(run_dir, true, view ? view->observer.get() : nullptr);
  if (!a.resume) log->info("profile {} copied as {}", a.profile, (std::filesystem::path(run_dir) / runfolder::kPlaybackProfileFileName).string());
  const auto lab = open_run_lab(in.config_path, "play", run_dir, !a.resume, log, in.config_origin);
  sequencer::EngineLab engine_lab = lab->engine_lab();
  keep_reference_at_centre(engine_lab);

  sequencer::SignalScope signals(interrupts);
  sequencer::ConsoleOperator console(std::cin, std::cerr, a.yes);
  sequencer::EngineOptions options;
  options.run_dir = run_dir;
  options.log = log;
  options.resume = a.resume.has_value();
  options.config_text = in.config_text;
  options.config_path = in.recorded_config_path();
  options.campaign_figures = campaign_figures(in.config);  // the links' request budgets, for the re-check
  options.cage = cage;
  if (cage_path) options.cage_path = *cage_path;
  options.operator_io = &console;
  options.interrupts = &interrupts;
  options.tty_progress = ::isatty(STDERR_FILENO) == 1;
  std::cerr << "helmcal play: " << profile << " on " << lab->describe() << " -> " << run_dir << "\n";
  if (view) {
    options.operator_io = view->op.get();
    options.observer = view->observer.get();
    view->server->publish({{"type", "state"}, {"run_dir", run_dir}});
    // The terminal only: the token is kept out of campaign.log and the run folder.
    std::cerr << "live view: " << view->server->url() << "\n" << std::flush;
  }

  sequencer::RunSummary summary;
  {
    sequencer::Engine engine(in.procedure, engine_lab, options);
    summary = engine.run();
  }
  if (view) view->publish_done(std::string(sequencer::to_string(summary.outcome)), summary.reason, false);
  std::printf("\nplayback %s: %s%s%s\n  results in    %s (playback.csv, playback_samples.csv, playback.json)\n",
              run_dir.c_str(), std::string(sequencer::to_string(summary.outcome)).c_str(),
              summary.reason.empty() ? "" : ": ", summary.reason.c_str(), run_dir.c_str());
  if (summary.outcome != sequencer::RunState::done) {
    std::cerr << "helmcal: the playback " << sequencer::to_string(summary.outcome)
              << "; continue it with `helmcal play --resume " << run_dir << "`\n";
    return kExitFailed;
  }
  return kExitDone;
}

}  // namespace

void add_play_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<PlayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "play", "Play a field profile (CSV t_s,bx_ut,by_ut,bz_ut; `helmcal orbit` writes one) through the coils and\n"
              "record the reference and the sensor (playback.csv). Runs the earth_field step first (or takes\n"
              "E_hat and K from --cage FILE). The whole\n"
              "profile is checked against the supply before anything moves (exit 2 at the first bad sample).");
  cmd->add_option("profile", args->profile, "the profile CSV (with --resume: default the one the run started with)");
  cmd->add_option("--config", args->config,
                  "lab config (default: the built-in simulated lab; with --resume: the config the run started with)");
  cmd->add_option("--speed", args->speed, "profile seconds per wall-clock second")->capture_default_str();
  cmd->add_option("--loop", args->loop, "times the profile is played")->capture_default_str();
  cmd->add_option("--out", args->out, "run folder to create (default: runs/<YYYYmmdd-HHMMSS>-play-<name>)");
  cmd->add_option("--resume", args->resume,
                  "continue the playback in this folder from its first update not on disk (alone: with the "
                  "profile, options and lab config it started with; given, they must be the same)");
  cmd->add_flag("--yes", args->yes, "confirm operator prompts without asking");
  cmd->add_option("--cage", args->cage, "use this cage.json (from an earlier run's earth_field step) instead of "
                                        "measuring E_hat and K again; refused if measured on another lab config");
  cmd->add_option("--max-age-h", args->max_age_h, "with --cage: warn when the file is older than this (default 8 h)");
  cmd->add_option("--calibration", args->calibration,
                  "a calibration.json (helmcal calibrate) to check in the loop: each sensor reading corrected\n"
                  "with it and compared with the applied field (playback.csv, playback.json); refused if rejected");
  cmd->add_option("--live", args->live,
                  "serve a live view of the playback in the browser at HOST:PORT (without a value 127.0.0.1:0, a "
                  "free port): updates, tracking error, the traces; prints the page's address with its control token")
      ->expected(0, 1);
  cmd->callback([&runner, args] {
    if (args->out && args->resume) throw CLI::ValidationError("--out and --resume", "give one of them, not both");
    if (args->profile.empty() && !args->resume) {
      throw CLI::ValidationError("profile", "give the profile CSV, or --resume DIR to continue a playback");
    }
    runner.run = [args]() -> int { return run_play(*args); };
  });
}

}  // namespace helmcal::app

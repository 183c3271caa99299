#pragma once
// One file per subcommand. Each add_*_command registers its options on `app`; its callback
// stores in `runner` the work to do, so main() runs it inside one place that maps errors to
// exit codes (0 done, 1 the job failed, 2 bad input or usage).
#include <CLI/CLI.hpp>

#include <functional>

namespace helmcal::app {

struct Runner {
  std::function<int()> run;
};

void add_calibrate_command(CLI::App& app, Runner& runner);  // cmd_calibrate.cpp
void add_apply_command(CLI::App& app, Runner& runner);      // cmd_apply.cpp
void add_report_command(CLI::App& app, Runner& runner);     // cmd_report.cpp
void add_run_command(CLI::App& app, Runner& runner);        // cmd_run.cpp
void add_validate_command(CLI::App& app, Runner& runner);   // cmd_validate.cpp
void add_simulate_command(CLI::App& app, Runner& runner);   // cmd_simulate.cpp
void add_bringup_commands(CLI::App& app, Runner& runner);   // cmd_bringup.cpp: ports, check, field, read
void add_identify_command(CLI::App& app, Runner& runner);  // cmd_identify.cpp
void add_relays_command(CLI::App& app, Runner& runner);    // cmd_relays.cpp
void add_guard_command(CLI::App& app, Runner& runner);      // cmd_guard.cpp: the guardian (hidden)
void add_serve_command(CLI::App& app, Runner& runner);      // cmd_serve.cpp
void add_orbit_command(CLI::App& app, Runner& runner);      // cmd_orbit.cpp
void add_play_command(CLI::App& app, Runner& runner);       // cmd_play.cpp
void add_hil_command(CLI::App& app, Runner& runner);        // cmd_hil.cpp

}  // namespace helmcal::app

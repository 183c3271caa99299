#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>

#include "app/commands.hpp"
#include "common/error.hpp"

int main(int argc, char** argv) {
  using namespace helmcal;
  CLI::App app{
      "helmcal: calibrate a satellite's magnetometer (HMC5883L) in a three-axis Helmholtz coil\n"
      "system, by the scalar method of Kliment et al. (Acta Phys. Pol. A 131, 1129).\n"
      "Fields are in uT, currents in A, times in s unless an option says otherwise."};
  app.set_version_flag("--version", std::string(HELMCAL_VERSION));
  app.require_subcommand(1, 1);

  app::Runner runner;
  app::add_run_command(app, runner);
  app::add_validate_command(app, runner);
  app::add_calibrate_command(app, runner);
  app::add_apply_command(app, runner);
  app::add_report_command(app, runner);
  app::add_simulate_command(app, runner);
  app::add_serve_command(app, runner);
  app::add_bringup_commands(app, runner);
  app::add_identify_command(app, runner);
  app::add_relays_command(app, runner);
  app::add_guard_command(app, runner);
  app::add_orbit_command(app, runner);
  app::add_play_command(app, runner);
  app::add_hil_command(app, runner);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the usage error
    return code == 0 ? kExitDone : kExitBadInput;
  }

  try {
    return runner.run ? runner.run() : kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "helmcal: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "helmcal: " << e.what() << "\n";
    return kExitFailed;
  }
}

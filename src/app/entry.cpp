#include "app/entry.hpp"


#include <exception>
#include <iostream>
#include <string>

#include "app/commands.hpp"
#include "common/error.hpp"

namespace helmcal::app {

int run_helmcal(int argc, char** argv, const char* version) {
  CLI::App app{
      "helmcal: calibrate a satellite's magnetometer (HMC5883L) in a three-axis Helmholtz coil\n"
      "system, by the scalar method of Kliment et al. (Acta Phys. Pol. A 131, 1129).\n"
      "Fields are in uT, currents in A, times in s unless an option says otherwise."};
  app.set_version_flag("--version", std::string(version));
  app.require_subcommand(1, 1);

  Runner runner;
  add_run_command(app, runner);
  add_validate_command(app, runner);
  add_calibrate_command(app, runner);
  add_apply_command(app, runner);
  add_report_command(app, runner);
  add_simulate_command(app, runner);
  add_serve_command(app, runner);
  add_bringup_commands(app, runner);
  add_identify_command(app, runner);
  add_relays_command(app, runner);
  add_guard_command(app, runner);
  add_orbit_command(app, runner);
  add_play_command(app, runner);
  add_hil_command(app, runner);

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

}  // namespace helmcal::app

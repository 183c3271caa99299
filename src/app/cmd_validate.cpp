// `helmcal validate PROCEDURE [--config FILE]`: every check `helmcal run` makes before touching
// hardware, and nothing else. Exit 0 valid, 2 with the file:line:column of the first problem.
#include <iostream>
#include <optional>
#include <string>
#include <variant>

#include "app/commands.hpp"
#include "app/run_inputs.hpp"
#include "common/error.hpp"

namespace helmcal::app {

namespace {
struct ValidateArgs {
  std::string procedure;
  std::optional<std::string> config;
};
}  // namespace

void add_validate_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "Check a procedure (keys, types, step order, and every current against the lab's limits)\n"
                  "without touching any hardware.");
  cmd->add_option("procedure", args->procedure, "procedure YAML file (procedures/*.yaml)")->required();
  cmd->add_option("--config", args->config, "lab config (default: the built-in simulated lab)");
  cmd->callback([&runner, args] {
    runner.run = [args]() -> int {
      const RunInputs in = load_and_validate(args->procedure, args->config);
      long points = 0;
      int sweeps = 0;
      for (const auto& s : in.procedure.steps) {
        if (const auto* sw = std::get_if<sequencer::SweepStep>(&s.body)) {
          points += sw->points;
          ++sweeps;
        }
      }
      std::cout << args->procedure << ": valid against " << in.config_path << " (" << in.procedure.steps.size()
                << " steps, " << sweeps << " sweeps, " << points << " points)\n"
                << "  campaign time " << predicted_text(in.procedure, in.config) << "\n";
      return kExitDone;
    };
  });
}

}  // namespace helmcal::app

// `helmcal validate PROCEDURE [--config FILE] [--explain]`: every check `helmcal run` makes before touching
// hardware, and nothing else. Exit 0 valid, 2 with the file:line:column of the first problem.
#include <iostream>
#include <optional>
#include <string>
#include <variant>

#include "app/commands.hpp"
#include "app/run_inputs.hpp"
#include "common/error.hpp"
#include "sequencer/campaign_explain.hpp"

namespace helmcal::app {

namespace {
struct ValidateArgs {
  std::string procedure;
  std::optional<std::string> config;
  bool explain = false;
};
}  // namespace

void add_validate_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "Check a procedure (keys, types, step order, and every current against the lab's limits)\n"
                  "without touching any hardware.");
  cmd->add_option("procedure", args->procedure, "procedure YAML file (procedures/*.yaml)")->required();
  cmd->add_option("--config", args->config, "lab config (default: the built-in simulated lab)");
  cmd->add_flag("--explain", args->explain,
                "say where the predicted time goes: per step the settle, sampling and supply time, the\n"
                "requests per link and what they are for, the polarity relays' flips");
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
      if (args->explain) {
        const sequencer::CampaignFigures figures = campaign_figures(in.config);
        std::cout << "  where the time goes (supply: its requests at the links' pace, the ramps at the slew "
                     "limit, the readback polls):\n"
                  << sequencer::explain_estimate(sequencer::estimate_campaign(in.procedure, figures), figures.supply);
      }
      return kExitDone;
    };
  });
}

}  // namespace helmcal::app

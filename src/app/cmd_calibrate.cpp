// PLACEHOLDER until its owner writes it: registers the subcommand so the executable links.
#include "app/commands.hpp"
#include "common/error.hpp"

namespace helmcal::app {
void add_calibrate_command(CLI::App& app, Runner& runner) {
  app.add_subcommand("calibrate", "(not built yet)")->callback([&runner] {
    runner.run = []() -> int { throw JobError("'calibrate' is not built yet"); };
  });
}
}  // namespace helmcal::app

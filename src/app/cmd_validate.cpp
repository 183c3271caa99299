// PLACEHOLDER until its owner writes it: registers the subcommand so the executable links.
#include "app/commands.hpp"
#include "common/error.hpp"

namespace helmcal::app {
void add_validate_command(CLI::App& app, Runner& runner) {
  app.add_subcommand("validate", "(not built yet)")->callback([&runner] {
    runner.run = []() -> int { throw JobError("'validate' is not built yet"); };
  });
}
}  // namespace helmcal::app

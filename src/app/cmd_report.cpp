// PLACEHOLDER until its owner writes it: registers the subcommand so the executable links.
#include "app/commands.hpp"
#include "common/error.hpp"

namespace helmcal::app {
void add_report_command(CLI::App& app, Runner& runner) {
  app.add_subcommand("report", "(not built yet)")->callback([&runner] {
    runner.run = []() -> int { throw JobError("'report' is not built yet"); };
  });
}
}  // namespace helmcal::app

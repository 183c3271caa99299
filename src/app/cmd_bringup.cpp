// PLACEHOLDER until its owner writes it: registers the subcommands so the executable links.
#include "app/commands.hpp"
#include "common/error.hpp"

namespace helmcal::app {
void add_bringup_commands(CLI::App& app, Runner& runner) {
  for (const char* name : {"ports", "check", "field", "read"}) {
    app.add_subcommand(name, "(not built yet)")->callback([&runner] {
      runner.run = []() -> int { throw JobError("not built yet"); };
    });
  }
}
}  // namespace helmcal::app

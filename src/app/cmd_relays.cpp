// `helmcal relays [--config FILE]`: the relay board's click test. With every coil at rest (zero
// current, its unit's output off) each polarity relay of the register map is energised, named as
// it clicks, and released once the operator confirms it was that coil's relay. Only the relays are
// written, never a setpoint or an output, so a wrong relay address clicks the wrong relay without
// driving a coil. Exit 0 when the operator confirmed every relay, 1 otherwise.
#include <cctype>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "session/lab_session.hpp"

namespace helmcal::app {

namespace {

struct RelaysArgs {
  std::optional<std::string> config;
};

// "y" or "yes" (any case) confirms; anything else, or the end of input, does not.
bool confirmed(std::istream& in) {
  std::string line;
  if (!std::getline(in, line)) return false;
  for (auto& c : line) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return line == "y" || line == "yes";
}

int run_relays(const RelaysArgs& args) {
  session::InstrumentSession lab(args.config, {"relays", ""});
  session::SupplyProbe& supply = lab.supply();
  const std::vector<hardware::RelayAtRest> relays = supply.polarity_relays();
  std::cout << "relays: " << lab.describe() << "\n";
  if (relays.empty()) {
    std::cout << "the register map has no polarity relays (a bipolar supply): nothing to click\n";
    return kExitDone;
  }
  supply.configure();  // connects, checks each unit's identity; writes nothing
  std::vector<std::string> not_confirmed;
  for (const auto& r : relays) {
    std::cout << r.channel << ": energising the " << r.channel << " coil's polarity relay (" << r.where
              << ") with the coil at rest. Did the relay that reverses the " << r.channel << " coil click? [y/N] "
              << std::flush;
    try {
      supply.set_relay_at_rest(r.index, true);
      const bool yes = confirmed(std::cin);
      supply.set_relay_at_rest(r.index, false);
      std::cout << (yes ? "" : "\n") << r.channel << ": released\n";
      if (!yes) not_confirmed.push_back(r.channel);
    } catch (...) {
      // Never leave a relay energised: the next activation expects them at rest.
      try {
        supply.set_relay_at_rest(r.index, false);
      } catch (const std::exception& e) {
        std::cerr << "helmcal: could not release the " << r.channel << " relay: " << e.what() << "\n";
      }
      throw;
    }
  }
  if (!not_confirmed.empty()) {
    std::string which;
    for (const auto& c : not_confirmed) which += (which.empty() ? "" : ", ") + c;
    std::cout << "not confirmed: " << which
              << ". Check the board's address and baud (supply.links of the relays), the relay's coil number "
                 "(channels.*.polarity.address) and its wiring (docs/bring-up.md)\n";
    return kExitFailed;
  }
  std::cout << "every relay confirmed\n";
  return kExitDone;
}

}  // namespace

void add_relays_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<RelaysArgs>();
  CLI::App* cmd = app.add_subcommand(
      "relays", "Click test of the polarity relays at rest (zero current, outputs off): each relay is\n"
                "energised and named, the operator confirms it, then it is released. Writes only the relays.");
  cmd->add_option("--config", args->config, "Lab config (default: the built-in simulated lab, config/simulated.yaml)");
  cmd->callback([&runner, args] { runner.run = [args] { return run_relays(*args); }; });
}

}  // namespace helmcal::app

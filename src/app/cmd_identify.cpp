// `helmcal identify [--config FILE]`: which unit answers on each Modbus link of the lab. For each
// supply channel with an identify register it reads, and only reads, the model id and, where the
// register map documents them (the RD60xx presets), the unit's serial number and firmware, then
// prints the `identify:` section that makes helmcal refuse a lab whose units changed ports.
// Exit 0 when every unit answered as the config expects, 1 otherwise.
#include <algorithm>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "session/lab_session.hpp"

namespace helmcal::app {

namespace {

struct IdentifyArgs {
  std::optional<std::string> config;
};

std::string or_dash(const std::string& s) { return s.empty() ? "-" : s; }

int run_identify(const IdentifyArgs& args) {
  session::InstrumentSession lab(args.config, {"identify", ""});
  const std::vector<hardware::UnitIdentity> units = lab.supply().identify_units();
  std::cout << "identify: " << lab.describe() << "\n";
  if (units.empty()) {
    std::cout << "the register map has no identify register: nothing to read (docs/modbus.md, identify)\n";
    return kExitDone;
  }
  bool all_good = true;
  bool any_serial = false;
  std::vector<std::vector<std::string>> rows{{"CHANNEL", "LINK", "UNIT", "MODEL ID", "SERIAL NUMBER", "FIRMWARE", "CONFIG"}};
  for (const auto& u : units) {
    if (!u.error.empty()) {
      all_good = false;
      rows.push_back({u.channel, u.link, std::to_string(u.unit_id), "no answer", "-", "-", "-"});
      continue;
    }
    std::string model = std::to_string(u.model_id) + (u.model_accepted ? " (fits)" : " (map expects " + u.model_expected + ")");
    all_good = all_good && u.model_accepted;
    std::string config = "-";
    if (!u.expect_serial.empty()) {
      const bool same = u.expect_serial == u.serial_number;
      all_good = all_good && same;
      config = "identify." + u.channel + " " + u.expect_serial + (same ? " (same)" : " (DIFFERENT)");
    }
    any_serial = any_serial || !u.serial_number.empty();
    rows.push_back({u.channel, u.link, std::to_string(u.unit_id), model, or_dash(u.serial_number), or_dash(u.firmware),
                    config});
  }
  std::vector<std::size_t> width(rows.front().size(), 0);
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t i = 0; i < r.size(); ++i) line += r[i] + (i + 1 < r.size() ? std::string(width[i] - r[i].size() + 2, ' ') : "");
    std::cout << line << "\n";
  }
  for (const auto& u : units) {
    if (!u.error.empty()) std::cout << "\n" << u.channel << ": " << u.error << "\n";
  }
  if (any_serial) {
    std::cout << "\nWith each unit on the link of its own coil axis (check with `helmcal field`), put this in the lab "
                 "config: helmcal then refuses a lab whose units came up on each other's ports.\nidentify:\n";
    for (const auto& u : units) {
      if (!u.serial_number.empty()) std::cout << "  " << u.channel << ": {serial_number: \"" << u.serial_number << "\"}\n";
    }
  }
  std::cout.flush();
  return all_good ? kExitDone : kExitFailed;
}

}  // namespace

void add_identify_command(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "identify", "Read which supply unit answers on each Modbus link (model id, serial number, firmware);\n"
                  "writes nothing. Prints the identify: section for the lab config.");
  cmd->add_option("--config", args->config, "Lab config (default: the built-in simulated lab, config/simulated.yaml)");
  cmd->callback([&runner, args] { runner.run = [args] { return run_identify(*args); }; });
}

}  // namespace helmcal::app

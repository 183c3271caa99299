// `helmcal simulate`: serve the simulated lab until SIGINT/SIGTERM, so that another process can
// drive it exactly as a real lab (docs/simulation.md).
#include <arpa/inet.h>

#include <iostream>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "session/lab_source.hpp"
#include "app/stop_signal.hpp"
#include "common/error.hpp"
#include "hardware/sim/simulated_lab.hpp"

namespace helmcal::app {

namespace {

struct SimulateOptions {
  std::string config;
  std::string endpoints_path;
  std::string write_config_path;
  std::string bind;
  int modbus_port = -1;
  int control_port = -1;
  std::string supply_link;  // tcp | rtu
};

int run_simulate(const SimulateOptions& o) {
  const std::string path = o.config.empty() ? session::default_lab_config_path() : o.config;
  hardware::LabConfig config = hardware::load_lab_config(path);
  if (!config.simulation || !config.simulation.IsMap()) {
    throw InputError(path + ": no 'simulation:' section, so there is nothing to simulate; "
                            "start from config/simulated.yaml (docs/simulation.md)");
  }
  // Options override the file; work on a copy (YAML nodes share their data).
  config.simulation = YAML::Clone(config.simulation);
  if (!o.bind.empty()) config.simulation["bind"] = o.bind;
  if (o.modbus_port >= 0) config.simulation["modbus_port"] = o.modbus_port;
  if (o.control_port >= 0) config.simulation["control_port"] = o.control_port;
  if (!o.supply_link.empty()) config.simulation["supply_link"] = o.supply_link;

  StopSignal stop;
  sim::SimulatedLab lab(config);
  lab.start();
  const auto e = lab.endpoints();
  if (!o.endpoints_path.empty()) lab.write_endpoints_json(o.endpoints_path);
  if (!o.write_config_path.empty()) lab.write_lab_config(o.write_config_path);

  std::cout << "helmcal simulate: " << config.name << " from " << path << "\n";
  if (lab.per_axis()) {
    // One Riden unit per axis and the relay board, each on its own link.
    const sim::PerAxisSupply& units = lab.per_axis_supply();
    for (const auto& [link, where] : e.modbus_links) {
      std::cout << "  supply     link " << link << ": modbus " << (units.rtu() ? "rtu " : "tcp ") << where
                << (units.rtu() ? " " + std::to_string(units.baud()) + " 8N1" : std::string()) << " (unit "
                << units.unit_id(sim::PerAxisSupply::link_index(link)) << ", "
                << (link == "relay" ? "relay board" : "Riden RD60xx") << ")\n";
    }
  } else {
    std::cout << "  supply     modbus tcp " << e.modbus << " (unit " << lab.supply().unit_id() << ")\n";
  }
  if (!e.modbus_rtu.empty()) {
    std::cout << "  supply     modbus rtu " << e.modbus_rtu << " 115200 8N1 (unit " << lab.supply().unit_id()
              << "; the lab config written points at this one)\n";
  }
  if (e.sensors.size() == 1 && e.sensors.begin()->first == hardware::kSingleSensorName) {
    std::cout << "  sensor     " << e.sensor << "\n";
  } else {
    // Several sensors: each by the lab's name, the first the primary.
    for (const auto& sensor : config.sensors) std::cout << "  sensor     " << sensor.name << ": " << e.sensors.at(sensor.name) << "\n";
  }
  std::cout
            << "  reference  " << e.reference << "\n"
            << "  control    " << e.control << "\n";
  if (!o.endpoints_path.empty()) std::cout << "  endpoints written to " << o.endpoints_path << "\n";
  if (!o.write_config_path.empty()) {
    std::cout << "  lab config written to " << o.write_config_path << " (use it as --config)\n";
  }
  const std::string bind = config.simulation["bind"] ? config.simulation["bind"].as<std::string>() : "127.0.0.1";
  if (bind != "127.0.0.1" && bind != "::1") {
    std::cout << "  WARNING: listening on " << bind << ", not loopback only: anyone who reaches this machine can "
              << "drive the simulated coils and the control\n";
  }
  std::cout << "running; Ctrl-C or SIGTERM stops it" << std::endl;

  stop.wait(std::nullopt, false);
  lab.stop();
  std::cout << "helmcal simulate: stopped; the simulated coils are at zero with outputs off" << std::endl;
  return kExitDone;
}

}  // namespace

void add_simulate_command(CLI::App& app, Runner& runner) {
  auto options = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "Run the simulated lab (Modbus TCP supply, pseudo-terminal magnetometers, simulation control) until "
      "SIGINT or SIGTERM, so another process can drive it as a real lab.");
  cmd->add_option("--config", options->config,
                  "Lab config with a simulation: section (default: the built-in config/simulated.yaml)");
  cmd->add_option("--endpoints", options->endpoints_path,
                  "Write the endpoints as JSON to FILE: modbus (host:port), sensor, reference (device paths), control");
  cmd->add_option("--write-config", options->write_config_path,
                  "Write a lab config pointing at the running simulator to FILE, for another process's --config");
  cmd->add_option("--bind", options->bind,
                  "Address to listen on (default 127.0.0.1, loopback only; 0.0.0.0 exposes the lab to the network)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            in6_addr scratch{};
            if (::inet_pton(AF_INET, text.c_str(), &scratch) == 1 || ::inet_pton(AF_INET6, text.c_str(), &scratch) == 1)
              return {};
            return "must be an IP address such as 127.0.0.1 (got '" + text + "')";
          },
          "IP"));
  cmd->add_option("--modbus-port", options->modbus_port, "TCP port of the Modbus supply (default: a free port)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--supply-link", options->supply_link,
                  "Also serve the supply as Modbus RTU on a pseudo-terminal (rtu), and point the written lab "
                  "config at it; tcp (the default) serves Modbus TCP only")
      ->check(CLI::IsMember({"tcp", "rtu"}));
  cmd->add_option("--control-port", options->control_port,
                  "TCP port of the simulation control (default: a free port)")
      ->check(CLI::Range(0, 65535));
  cmd->callback([options, &runner] { runner.run = [options] { return run_simulate(*options); }; });
}

}  // namespace helmcal::app

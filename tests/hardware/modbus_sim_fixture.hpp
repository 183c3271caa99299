#pragma once
// The simulated supply behind a real libmodbus TCP server on loopback, and a driver config that
// points at it through the shipped preset, for the Modbus driver tests.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/clock.hpp"
#include "hardware/modbus/supply_config.hpp"
#include "hardware/sim/modbus_server.hpp"
#include "hardware/sim/sim_supply.hpp"
#include "hardware/sim/world.hpp"

namespace helmcal::testing {

inline std::string preset_path(const std::string& name) {
  return std::string(HELMCAL_SOURCE_DIR) + "/config/presets/" + name;
}

// A `supply:` section for the simulated supply on `port`, as YAML; `extra` is YAML merged on top
// (keys of the supply section, e.g. "limits: {...}"), each replacing the key of the same name).
inline std::string sim_supply_yaml(int port, const std::string& extra = "") {
  const std::string text = "register_map: " + preset_path("simulated-supply.yaml") +
                           "\nname: test supply\nlink: {type: tcp, host: 127.0.0.1, port: " + std::to_string(port) +
                           ", response_timeout_ms: 100, retries: 2, reconnect_attempts: 3, reconnect_backoff_ms: 10, "
                           "reconnect_backoff_max_ms: 40}\n"
                           "limits: {max_current_a: 2.0, max_slew_a_per_s: 100.0, readback_tolerance_a: 0.005}\n"
                           "ramp_step_ms: 5\nsettle_timeout_ms: 500\npoll_interval_ms: 2\n";
  YAML::Node node = YAML::Load(text);
  if (!extra.empty()) {
    for (const auto& entry : YAML::Load(extra)) node[entry.first.as<std::string>()] = entry.second;
  }
  return YAML::Dump(node);
}

// The same, parsed.
inline hardware::SupplyConfig sim_supply_config(int port, const std::string& extra = "") {
  return hardware::parse_supply_config(YAML::Load(sim_supply_yaml(port, extra)), "test-lab.yaml");
}

// The world runs on `clock`: pass a ManualClock, and the same one to the driver, and the driver's
// ramp pacing and settle polling move the simulated coils' time instead of sleeping.
struct SimSupplyRig {
  explicit SimSupplyRig(sim::SimSupplyConfig supply_config = quiet(), double tau_s = 0.001, Clock& clock = real_clock())
      : world(world_config(tau_s), clock), supply(world, supply_config), server(supply) {
    server.start();
  }

  static sim::SimSupplyConfig quiet() {
    sim::SimSupplyConfig c;
    c.readback_noise_a = 0.0002;
    c.slew_a_per_s = 0;  // the driver's own ramp is under test; the device follows at once
    return c;
  }
  static sim::WorldConfig world_config(double tau_s) {
    sim::WorldConfig w;
    w.coil_time_constant_s = tau_s;
    return w;
  }

  sim::World world;
  sim::SimSupply supply;
  sim::ModbusServer server;
};

}  // namespace helmcal::testing

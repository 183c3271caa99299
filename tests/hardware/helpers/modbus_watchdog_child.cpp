// The child of ModbusFaults.WatchdogTurnsOutputsOffWhenTheClientIsKilled: activates the supply
// of the config in argv[1] (the YAML of a `supply:` section), sets 0.7 A on x, and holds until the
// test kills it with SIGKILL. A program of its own, not a test that skips itself when not spawned,
// so that ctest lists no helper as a skipped test.
#include <unistd.h>

#include <cstdio>
#include <exception>

#include <yaml-cpp/yaml.h>

#include "hardware/modbus/modbus_coil_supply.hpp"
#include "hardware/modbus/supply_config.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: modbus_watchdog_child SUPPLY_YAML (run by test_hardware, not by hand)\n");
    return 2;
  }
  try {
    helmcal::hardware::ModbusCoilSupply supply(
        helmcal::hardware::parse_supply_config(YAML::Load(argv[1]), "modbus_watchdog_child"));
    supply.activate();
    supply.set_currents({0.7, 0.0, 0.0});
    // The supply's keep-alive thread feeds the device's watchdog; this thread waits for the kill.
    for (;;) ::pause();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "modbus_watchdog_child: %s\n", e.what());
    return 1;
  }
}

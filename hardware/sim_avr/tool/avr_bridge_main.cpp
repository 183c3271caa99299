// helmcal-avr-bridge: the bridge firmware running in simavr on a pty, for bring-up by hand and the
// CLI tests: point a lab config's sensor.serial.path at the path it prints.
//   helmcal-avr-bridge [--elf FILE] [--chip hmc5883l|no-ready|qmc5883l|none] [--field-ut X Y Z]
//                      [--link PATH]
// Runs until SIGINT or SIGTERM. Exit 2 on bad arguments.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "hardware/sim_avr/emulated_bridge.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int usage(const std::string& why) {
  fmt::print(stderr,
             "helmcal-avr-bridge: {}\nusage: helmcal-avr-bridge [--elf FILE] [--chip hmc5883l|no-ready|qmc5883l|none] "
             "[--field-ut X Y Z] [--link PATH]\n",
             why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using helmcal::sim_avr::BusChip;
  helmcal::sim_avr::EmulatedBridgeConfig config;
  config.elf_path = helmcal::sim_avr::built_firmware_elf();
  std::array<double, 3> field_gauss{0.20, 0.015, 0.435};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--elf" && has_value) {
      config.elf_path = argv[++i];
    } else if (a == "--link" && has_value) {
      config.link_path = argv[++i];
    } else if (a == "--chip" && has_value) {
      const std::string c = argv[++i];
      if (c == "hmc5883l") config.chip = BusChip::hmc5883l;
      else if (c == "no-ready") config.hmc.sets_ready_bit = false;
      else if (c == "qmc5883l") config.chip = BusChip::qmc5883l;
      else if (c == "none") config.chip = BusChip::none;
      else return usage("--chip " + c + ": use hmc5883l, no-ready, qmc5883l or none");
    } else if (a == "--field-ut" && i + 3 < argc) {
      for (double& f : field_gauss) {
        char* end = nullptr;
        const char* text = argv[++i];
        f = std::strtod(text, &end) / 100.0;
        if (end == text || *end != '\0') return usage(fmt::format("--field-ut: '{}' is not a number (uT)", text));
      }
    } else {
      return usage("unknown or incomplete argument '" + a + "'");
    }
  }
  config.field_gauss = [field_gauss] { return field_gauss; };
  try {
    helmcal::sim_avr::EmulatedBridge bridge(config);
    bridge.start();
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    fmt::print("pty {}\n", bridge.path());
    std::fflush(stdout);
    while (g_stop == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    bridge.stop();
  } catch (const std::exception& e) {
    return usage(e.what());
  }
  return 0;
}

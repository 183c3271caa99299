#pragma once
// The bridge firmware itself (build/firmware/hmc5883l_bridge.elf, scripts/firmware.sh) run as an
// ATmega328P at 16 MHz in simavr, with the chip on its I2C bus and its UART on a pseudo-terminal:
// the project's driver talks to the real sketch through it, as it would to an Arduino on USB.
// The chip is Hmc5883lChip (hardware/sim/hmc5883l_chip.hpp), the model sim_sensor also uses.
#include <array>
#include <functional>
#include <memory>
#include <string>

#include "hardware/sim/hmc5883l_chip.hpp"

namespace helmcal::sim_avr {

enum class BusChip {
  hmc5883l,  // the chip of the datasheet at 0x1E
  qmc5883l,  // a GY-271 board with a QMC5883L at 0x0D instead
  none,      // nothing answers (SDA/SCL not wired)
};

struct EmulatedBridgeConfig {
  std::string elf_path;
  BusChip chip = BusChip::hmc5883l;
  sim::Hmc5883lChipConfig hmc;  // sets_ready_bit = false: the clone that never sets RDY
  // The field at the element in gauss, chip axes X, Y, Z (noise included, if any).
  std::function<std::array<double, 3>()> field_gauss = [] { return std::array<double, 3>{0.2, 0.015, 0.435}; };
  std::string link_path;  // optional symlink to the pty, like /dev/serial/by-id/...
};

class EmulatedBridge {
 public:
  explicit EmulatedBridge(EmulatedBridgeConfig config);  // loads the ELF; throws std::runtime_error
  ~EmulatedBridge();
  EmulatedBridge(const EmulatedBridge&) = delete;
  EmulatedBridge& operator=(const EmulatedBridge&) = delete;

  void start();  // runs the AVR on a thread of its own, paced to real time
  void stop();
  std::string path() const;  // the pty (or the link)
  double avr_seconds() const;  // emulated time since reset

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The firmware the build made (HELMCAL_FIRMWARE_ELF at configure time), or "".
std::string built_firmware_elf();

}  // namespace helmcal::sim_avr

#pragma once
// A simulated Modbus relay board on its own link: the reversing relays of a lab whose coil
// supplies are unipolar units, one per axis (a lab of Riden units). Relays 1..3 (coils 0..2)
// reverse the x, y and z coils through CoilWiring; the others are there but wired to nothing.
// Modelled from the boards' public documentation (as polarity_relays.hpp cites): 8 relays on coils
// 0..7 (Waveshare "Modbus RTU Relay" wiki), function 01 reads them, 05 sets one (0xFF00 on,
// 0x0000 off, anything else illegal) and 15 sets several; no registers are used. Other functions
// are refused (exception 1). Factory unit id 1.
#include <mutex>

#include "hardware/sim/coil_wiring.hpp"
#include "hardware/sim/modbus_device.hpp"

namespace helmcal::sim {

class SimRelayBoard : public ModbusDevice {
 public:
  static constexpr int kRelayCount = 8;

  explicit SimRelayBoard(CoilWiring& wiring, int unit_id = 1) : wiring_(wiring), unit_id_(unit_id) {}

  int unit_id() const override { return unit_id_; }
  bool answers_function(int fc) const override { return fc == 1 || fc == 5 || fc == 15; }
  int holding_count() const override { return 0; }
  int coil_count() const override { return kRelayCount; }
  std::vector<std::uint16_t> read_holding() override { return {}; }
  std::vector<bool> read_coils() const override;
  std::optional<std::string> check_write(int, std::uint16_t) const override { return "the relay board has no registers"; }
  void write_holding(int, std::uint16_t) override {}
  void write_coil(int address, bool on) override;

 private:
  CoilWiring& wiring_;
  const int unit_id_;
  mutable std::mutex mutex_;
  bool unwired_[kRelayCount] = {};  // relays 4..8: switch, drive nothing
};

}  // namespace helmcal::sim

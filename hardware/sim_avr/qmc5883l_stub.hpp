#pragma once
// The QMC5883L (QST) that many GY-271 boards carry instead of the HMC5883L, only as far as the
// bridge sees it when it looks for its chip: it answers at I2C 0x0D, and its register 0x0D (chip
// id) reads 0xFF (QMC5883L datasheet 1.0, register map). Its data registers are never read.
#include <array>
#include <cstdint>

namespace helmcal::sim_avr {

inline constexpr std::uint8_t kQmcI2cAddress = 0x0D;

class Qmc5883lStub {
 public:
  Qmc5883lStub() { registers_[0x0D] = 0xFF; }
  void start(bool reading) { pointer_pending_ = !reading; }
  void write(std::uint8_t byte) {
    if (pointer_pending_) {
      pointer_ = byte;
      pointer_pending_ = false;
    } else if (pointer_ < registers_.size()) {
      registers_[pointer_++] = byte;
    }
  }
  std::uint8_t read() { return pointer_ < registers_.size() ? registers_[pointer_++] : 0; }

 private:
  std::array<std::uint8_t, 14> registers_{};
  std::uint8_t pointer_ = 0;
  bool pointer_pending_ = false;
};

}  // namespace helmcal::sim_avr

#pragma once
// A device on the emulated ATmega328P's I2C bus (simavr's TWI messages), as the bus sees it:
// START with an address, written bytes, read bytes, STOP. The devices are Hmc5883lChip (the
// register model shared with the pty simulator) and the QMC5883L a clone board may carry.
#include <cstdint>
#include <functional>
#include <memory>

struct avr_t;
struct avr_irq_t;

namespace helmcal::sim_avr {

struct TwiDevice {
  std::uint8_t address = 0;                        // 7-bit
  std::function<void(bool reading)> start;          // addressed START; reading: the R/W bit is 1
  std::function<void(std::uint8_t)> write;
  std::function<std::uint8_t()> read;
  std::function<void()> stop;
};

// `device` on TWI 0 of `avr` while this lives (destroy it before the AVR). `before` runs before
// each bus event, to bring the chip's measurements up to the AVR's time.
class TwiSlave {
 public:
  TwiSlave(avr_t* avr, TwiDevice device, std::function<void()> before);
  ~TwiSlave();
  TwiSlave(const TwiSlave&) = delete;
  TwiSlave& operator=(const TwiSlave&) = delete;
  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace helmcal::sim_avr

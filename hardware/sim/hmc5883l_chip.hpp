#pragma once
// The HMC5883L itself, register by register, read from the Honeywell datasheet (HMC5883L
// "3-Axis Digital Compass IC", Form #900405 Rev E, pages cited beside each fact). It is the one
// model of the chip in this project: the simavr bridge emulation (hardware/sim_avr) puts it on
// the emulated I2C bus under the real firmware, and the pty simulator (sim_sensor) drives the same
// registers, so the two cannot disagree about what the chip measures.
//
// It has no clock of its own: the owner calls advance_to(t_s) with its time (the AVR's cycle
// count, or the simulated lab's clock) and the chip makes the measurements that are due.
#include <array>
#include <cstdint>
#include <functional>

namespace helmcal::sim {

// Register addresses (datasheet p.11, Table 5).
enum Hmc5883lRegister : std::uint8_t {
  kRegConfigA = 0,
  kRegConfigB = 1,
  kRegMode = 2,
  kRegDataXMsb = 3,  // X, Z, Y, each MSB first (p.11; the order is X, Z, Y, not X, Y, Z)
  kRegStatus = 9,
  kRegIdentA = 10,  // 'H', '4', '3' (p.16)
  kRegCount = 13,
};
inline constexpr std::uint8_t kHmcI2cAddress = 0x1E;  // 7-bit (p.10: 0x3C write, 0x3D read)
inline constexpr std::uint8_t kStatusReady = 0x01;    // RDY (p.16, Table 17)
inline constexpr std::uint8_t kStatusLock = 0x02;     // LOCK
// The ADC's range is -2048..2047 at every gain; beyond it, or on a math overflow in a bias
// measurement, the data register holds -4096 (p.15, "Data Output X Registers A and B").
inline constexpr int kHmcAdcMin = -2048;
inline constexpr int kHmcAdcMax = 2047;
inline constexpr int kHmcOverflowCode = -4096;
// A measurement takes about 6 ms (p.19: "Wait 6 ms or monitor status register").
inline constexpr double kHmcMeasurementS = 0.006;

struct Hmc5883lChipConfig {
  // The self-test strap's field per chip axis: about 1.16 Ga on X and Y, 1.08 Ga on Z at 390
  // LSb/Ga -> +452 and +421 counts (p.19, "Self Test Operation"). 0 on an axis: a dead strap.
  std::array<double, 3> bias_gauss{1.16, 1.16, 1.08};
  // An axis whose element is dead reads 0 whatever the field (a broken bridge in the chip).
  std::array<bool, 3> dead_axis{false, false, false};
  // A clone at 0x1E whose status register never sets RDY (many GY-271 boards): false.
  bool sets_ready_bit = true;
};

class Hmc5883lChip {
 public:
  // The field at the element, in gauss, in chip axes X, Y, Z, at time t_s. Called once per
  // acquisition (averaging calls it several times), so noise may be added in it.
  using FieldSource = std::function<std::array<double, 3>(double t_s)>;

  Hmc5883lChip(Hmc5883lChipConfig config, FieldSource field);

  // I2C, as the bus sees it (p.11-12, "Register Access"): a write transaction's first byte sets
  // the register pointer, the next bytes are written from it; a read returns bytes from it.
  void i2c_start();  // a START (or repeated START) addressed to the chip
  void i2c_write(std::uint8_t byte);
  std::uint8_t i2c_read();
  void i2c_stop();

  // Runs the measurements due up to t_s (continuous and single mode, at the CRA rate).
  void advance_to(double t_s);
  // One measurement now, whatever the mode: the pty simulator's bridge samples on its own tick.
  void measure_now(double t_s);

  std::uint8_t peek(std::uint8_t reg) const { return registers_[reg]; }
  int gain_lsb_per_gauss() const;  // the gain the next measurement uses
  double output_rate_hz() const;   // CRA DO bits (p.12, Table 5)
  int samples_averaged() const;    // CRA MA bits: 1, 2, 4, 8

 private:
  void write_register(std::uint8_t reg, std::uint8_t value);
  std::uint8_t read_register(std::uint8_t reg);
  void advance_pointer();
  void measure(double t_s);
  std::array<double, 3> averaged_field(double t_s, int samples) const;
  void store(const std::array<int, 3>& xyz);

  Hmc5883lChipConfig config_;
  FieldSource field_;
  std::array<std::uint8_t, kRegCount> registers_{};
  std::uint8_t pointer_ = 0;
  bool pointer_pending_ = false;  // the next written byte is the pointer
  std::uint8_t data_bytes_read_ = 0;  // of the six data registers since the last measurement
  int effective_gain_index_;  // the first measurement after a CRB change keeps the old gain (p.13)
  double next_measurement_s_ = -1;  // < 0: none scheduled
  double ready_clear_until_s_ = -1;  // RDY comes back then (< 0: not pending)
  double now_s_ = 0;
};

}  // namespace helmcal::sim

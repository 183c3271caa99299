#include "hardware/sim/hmc5883l_chip.hpp"

#include <cmath>

namespace helmcal::sim {
namespace {

// Gain per CRB GN2..GN0 (p.13, Table 9), LSb per gauss.
constexpr std::array<int, 8> kGainLsbPerGauss{1370, 1090, 820, 660, 440, 390, 330, 230};
// Output rate per CRA DO2..DO0 in continuous mode (p.12, Table 5); 7 is reserved (taken as 75).
constexpr std::array<double, 8> kRateHz{0.75, 1.5, 3.0, 7.5, 15.0, 30.0, 75.0, 75.0};
// Defaults at power-on (p.12-14): CRA 0x10 (1 sample, 15 Hz, normal), CRB 0x20 (1090 LSb/Ga),
// mode 0x01 (single measurement).
constexpr std::uint8_t kDefaultConfigA = 0x10;
constexpr std::uint8_t kDefaultConfigB = 0x20;
constexpr std::uint8_t kDefaultMode = 0x01;
// RDY stays clear for 250 us once the chip starts writing new data (p.16, Table 17).
constexpr double kReadyClearS = 250e-6;

enum class Bias { normal, positive, negative };

Bias bias_of(std::uint8_t config_a) {
  switch (config_a & 0x03) {  // MS1..MS0 (p.12, Table 6)
    case 1: return Bias::positive;
    case 2: return Bias::negative;
    default: return Bias::normal;  // 3 is reserved: measured as normal
  }
}

int mode_of(std::uint8_t mode) { return mode & 0x03; }  // MD1..MD0: 0 continuous, 1 single, 2-3 idle
int gain_index_of(std::uint8_t config_b) { return (config_b >> 5) & 0x07; }

int to_adc(double counts) {
  const long c = std::lround(counts);
  return (c < kHmcAdcMin || c > kHmcAdcMax) ? kHmcOverflowCode : static_cast<int>(c);
}

}  // namespace

Hmc5883lChip::Hmc5883lChip(Hmc5883lChipConfig config, FieldSource field)
    : config_(config), field_(std::move(field)) {
  registers_[kRegConfigA] = kDefaultConfigA;
  registers_[kRegConfigB] = kDefaultConfigB;
  registers_[kRegMode] = kDefaultMode;
  registers_[kRegIdentA] = 'H';
  registers_[kRegIdentA + 1] = '4';
  registers_[kRegIdentA + 2] = '3';
  effective_gain_index_ = gain_index_of(kDefaultConfigB);
  // Single mode at power-on: one measurement is made (p.14, Table 12).
  next_measurement_s_ = kHmcMeasurementS;
}

int Hmc5883lChip::gain_lsb_per_gauss() const { return kGainLsbPerGauss[static_cast<std::size_t>(effective_gain_index_)]; }
double Hmc5883lChip::output_rate_hz() const { return kRateHz[(registers_[kRegConfigA] >> 2) & 0x07]; }
int Hmc5883lChip::samples_averaged() const { return 1 << ((registers_[kRegConfigA] >> 5) & 0x03); }

void Hmc5883lChip::i2c_start() { pointer_pending_ = true; }

void Hmc5883lChip::i2c_write(std::uint8_t byte) {
  if (pointer_pending_) {
    pointer_ = byte;
    pointer_pending_ = false;
    return;
  }
  write_register(pointer_, byte);
  advance_pointer();
}

std::uint8_t Hmc5883lChip::i2c_read() {
  pointer_pending_ = false;
  const std::uint8_t value = read_register(pointer_);
  advance_pointer();
  return value;
}

void Hmc5883lChip::i2c_stop() { pointer_pending_ = false; }

// p.11: "If (address pointer = 09) then address pointer = 03; else if (address pointer >= 12)
// then address pointer = 0; else (address pointer) = (address pointer) + 1", applied after each
// access: reading the six data bytes from 03 ends back at 03, reading 10..12 ends at 00.
void Hmc5883lChip::advance_pointer() {
  if (pointer_ == 8) {
    pointer_ = kRegDataXMsb;
  } else if (pointer_ >= 12) {
    pointer_ = 0;
  } else {
    ++pointer_;
  }
}

void Hmc5883lChip::write_register(std::uint8_t reg, std::uint8_t value) {
  // Only CRA, CRB and mode are writable; a write elsewhere is ignored (p.11).
  if (reg == kRegConfigA) {
    registers_[reg] = value & 0x7F;  // CRA7 must be cleared (p.12)
    registers_[kRegStatus] &= static_cast<std::uint8_t>(~kStatusLock);  // a CRA change unlocks (p.16)
    data_bytes_read_ = 0;
  } else if (reg == kRegConfigB) {
    registers_[reg] = value & 0xE0;  // CRB4..0 must be cleared (p.13)
  } else if (reg == kRegMode) {
    registers_[reg] = value & 0x83;
    registers_[kRegStatus] &= static_cast<std::uint8_t>(~kStatusLock);
    data_bytes_read_ = 0;
    // Continuous or single mode starts a measurement now; idle stops them (p.14, Table 12).
    next_measurement_s_ = mode_of(value) <= 1 ? now_s_ + kHmcMeasurementS : -1;
  }
}

std::uint8_t Hmc5883lChip::read_register(std::uint8_t reg) {
  if (reg >= kRegCount) return 0;  // "Any attempt to read an invalid address location returns 0's" (p.11)
  if (reg >= kRegDataXMsb && reg < kRegStatus) {
    // LOCK: set once some but not all six data bytes are read; new data waits until all six are
    // (p.16, Table 17).
    ++data_bytes_read_;
    registers_[kRegStatus] |= kStatusLock;
    if (data_bytes_read_ >= 6) {
      registers_[kRegStatus] &= static_cast<std::uint8_t>(~kStatusLock);
      data_bytes_read_ = 0;
    }
  } else if (reg == kRegMode) {
    registers_[kRegStatus] |= kStatusLock;  // "Mode register has been read" locks too (p.16)
  }
  return registers_[reg];
}

void Hmc5883lChip::advance_to(double t_s) {
  while (next_measurement_s_ >= 0 && next_measurement_s_ <= t_s) {
    const double at = next_measurement_s_;
    now_s_ = at;
    measure(at);
    if (mode_of(registers_[kRegMode]) == 0) {
      next_measurement_s_ = at + 1.0 / output_rate_hz();
    } else {
      // Single mode: back to idle once the data is in (p.14, Table 12).
      registers_[kRegMode] = static_cast<std::uint8_t>((registers_[kRegMode] & 0x80) | 0x03);
      next_measurement_s_ = -1;
    }
  }
  now_s_ = t_s;
  if (ready_clear_until_s_ >= 0 && now_s_ >= ready_clear_until_s_) {
    if (config_.sets_ready_bit) registers_[kRegStatus] |= kStatusReady;
    ready_clear_until_s_ = -1;
  }
}

void Hmc5883lChip::measure_now(double t_s) {
  now_s_ = t_s;
  measure(t_s);
  if (config_.sets_ready_bit) registers_[kRegStatus] |= kStatusReady;
  ready_clear_until_s_ = -1;
}

std::array<double, 3> Hmc5883lChip::averaged_field(double t_s, int samples) const {
  std::array<double, 3> sum{};
  for (int i = 0; i < samples; ++i) {
    const auto f = field_(t_s);
    for (std::size_t a = 0; a < 3; ++a) sum[a] += config_.dead_axis[a] ? 0.0 : f[a];
  }
  for (double& s : sum) s /= samples;
  return sum;
}

void Hmc5883lChip::measure(double t_s) {
  // New data waits while a read of the six data bytes is under way (LOCK, p.16).
  if ((registers_[kRegStatus] & kStatusLock) != 0) return;
  const double gain = gain_lsb_per_gauss();
  const int samples = samples_averaged();
  const Bias bias = bias_of(registers_[kRegConfigA]);
  const auto external = averaged_field(t_s, samples);
  std::array<int, 3> out{};
  for (std::size_t a = 0; a < 3; ++a) out[a] = to_adc(external[a] * gain);
  if (bias != Bias::normal) {
    // Self test (p.19): a first acquisition of the external field, a second with the strap
    // excited, and the first subtracted from the second: the registers hold the difference.
    const double sign = bias == Bias::positive ? 1.0 : -1.0;
    const auto biased = averaged_field(t_s, samples);
    for (std::size_t a = 0; a < 3; ++a) {
      const double strap = config_.dead_axis[a] ? 0.0 : sign * config_.bias_gauss[a];
      const int second = to_adc((biased[a] + strap) * gain);
      const int first = out[a];
      // Either acquisition saturated, or the difference beyond the ADC: -4096 (p.15).
      out[a] = (first == kHmcOverflowCode || second == kHmcOverflowCode) ? kHmcOverflowCode
                                                                          : to_adc(second - first);
    }
  }
  store(out);
  // The gain written to CRB applies from the second measurement after the change (p.13).
  effective_gain_index_ = gain_index_of(registers_[kRegConfigB]);
}

void Hmc5883lChip::store(const std::array<int, 3>& xyz) {
  // Register order X, Z, Y (p.11, Table 5), two's complement MSB first (p.15).
  const std::array<int, 3> xzy{xyz[0], xyz[2], xyz[1]};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto v = static_cast<std::uint16_t>(static_cast<std::int16_t>(xzy[k]));
    registers_[kRegDataXMsb + 2 * k] = static_cast<std::uint8_t>(v >> 8);
    registers_[kRegDataXMsb + 2 * k + 1] = static_cast<std::uint8_t>(v & 0xFF);
  }
  // RDY clears while the chip writes, and stays clear 250 us (p.16); then it is set.
  registers_[kRegStatus] &= static_cast<std::uint8_t>(~kStatusReady);
  ready_clear_until_s_ = now_s_ + kReadyClearS;
  data_bytes_read_ = 0;
}

}  // namespace helmcal::sim

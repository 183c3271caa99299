#include "hardware/sim/sim_riden_unit.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace helmcal::sim {

namespace {

constexpr double kMaxVoltageV = 60.0;  // the RD60xx family's output range, 0-60 V (its model names)

std::uint16_t counts(double value, double per_count) {
  return static_cast<std::uint16_t>(std::clamp(std::round(value / per_count), 0.0, 65535.0));
}

// The registers Baldanos/rd6006 registers.md lists as readings of the unit.
bool is_reading(int address) {
  return (address >= SimRidenUnit::kModelId && address <= 7) ||
         (address >= SimRidenUnit::kVOut && address <= SimRidenUnit::kVIn) || address == SimRidenUnit::kProtection ||
         address == SimRidenUnit::kCvCc;
}

}  // namespace

RidenModel riden_model(long id) {
  if (id >= 60060 && id <= 60064) return {"RD6006", 0.001, 0.01, 6.0};
  if (id == 60065) return {"RD6006P", 0.0001, 0.001, 6.0};
  if (id >= 60120 && id <= 60129) return {"RD6012", 0.01, 0.01, 12.0};
  if (id >= 60180 && id <= 60189) return {"RD6018", 0.01, 0.01, 18.0};
  if (id >= 60240 && id <= 60249) return {"RD6024", 0.01, 0.01, 24.0};
  return {"unknown Riden model " + std::to_string(id), 0.01, 0.01, 12.0};
}

SimRidenUnit::SimRidenUnit(CoilWiring& wiring, SimRidenConfig config)
    : wiring_(wiring), config_(std::move(config)), model_(riden_model(config_.model_id)), regs_(kRegisterCount, 0) {
  rng_.seed(config_.seed + static_cast<std::uint64_t>(config_.axis));
  // Registers 1-2: the serial number, high word first, which the Riden tools show as 8 decimal
  // digits (Baldanos/rd6006 registers.md; rd6006/rd6006.py status(): regs[1] << 16 | regs[2],
  // "%08d"; ShayBox/Riden riden/riden.py get_sn). One per unit here, so that a swapped link shows:
  // 00010000 on x, 00010001 on y, 00010002 on z.
  const long serial = 10000 + config_.axis;
  regs_[kModelId] = static_cast<std::uint16_t>(config_.model_id);
  regs_[kSerialHigh] = static_cast<std::uint16_t>(serial >> 16);
  regs_[kSerialLow] = static_cast<std::uint16_t>(serial & 0xFFFF);
  regs_[kFirmware] = 128;  // "1.28" (Baldanos/rd6006 rd6006.py divides by 100)
  regs_[kTempC] = 25;
  regs_[kVSet] = counts(config_.v_set_v, model_.volts_per_count);
  regs_[kVIn] = counts(config_.input_voltage_v, 0.01);  // V-IN at 10 mV per count (rd6006.py)
  regs_[kCvCc] = 1;
  regs_[80] = regs_[kVSet];                                                   // M0 V
  regs_[82] = counts(kMaxVoltageV + 2.0, model_.volts_per_count);             // M0 OVP
  regs_[kM0Ocp] = counts(model_.max_current_a + 0.1, model_.amps_per_count);  // M0 OCP
}

bool SimRidenUnit::answers_function(int fc) const { return fc == 3 || fc == 6 || fc == 16; }

std::vector<std::uint16_t> SimRidenUnit::read_holding() {
  std::lock_guard lock(mutex_);
  // The readings, measured now: the coil's current through the relay, as the unit's meter sees
  // it (a unipolar meter reads no less than zero), quantised to the model's resolution.
  const double terminal_a = wiring_.terminal_current_a(config_.axis);
  const double i_out_a = std::max(0.0, terminal_a + config_.readback_noise_a * noise_(rng_));
  const double v_out_v = std::abs(terminal_a) * config_.coil_resistance_ohm;
  regs_[kIOut] = counts(i_out_a, model_.amps_per_count);
  regs_[kVOut] = counts(v_out_v, model_.volts_per_count);
  const auto power = static_cast<std::uint32_t>(std::round(i_out_a * v_out_v / 0.01));  // 10 mW per count
  regs_[kPowerHigh] = static_cast<std::uint16_t>(power >> 16);
  regs_[kPowerLow] = static_cast<std::uint16_t>(power & 0xFFFF);
  return regs_;
}

std::optional<std::string> SimRidenUnit::check_write(int address, std::uint16_t value) const {
  std::lock_guard lock(mutex_);
  if (is_reading(address)) return fmt::format("register {} is a reading of the unit, not a setting", address);
  if (address == kISet && value * model_.amps_per_count > model_.max_current_a + 1e-9) {
    return fmt::format("I-SET {:.4f} A is beyond the {}'s {} A", value * model_.amps_per_count, model_.name,
                       model_.max_current_a);
  }
  if (address == kVSet && value * model_.volts_per_count > kMaxVoltageV + 1e-9) {
    return fmt::format("V-SET {:.3f} V is beyond {} V", value * model_.volts_per_count, kMaxVoltageV);
  }
  if (address == kOutput && value > 1) return "output enable takes 0 or 1";
  return std::nullopt;
}

void SimRidenUnit::write_holding(int address, std::uint16_t value) {
  std::lock_guard lock(mutex_);
  if (address < 0 || address >= kRegisterCount) return;
  ++writes_;
  // Switching the output on again acknowledges a latched protection, as its front panel does.
  if (address == kOutput && value == 1) regs_[kProtection] = 0;
  regs_[static_cast<std::size_t>(address)] = value;
  apply_locked();
}

void SimRidenUnit::apply_locked() {
  const bool on = regs_[kOutput] == 1;
  const double i_set_a = regs_[kISet] * model_.amps_per_count;
  const double v_limit_a = regs_[kVSet] * model_.volts_per_count / config_.coil_resistance_ohm;
  const double out_a = on ? std::min(i_set_a, v_limit_a) : 0.0;
  regs_[kCvCc] = on && i_set_a > v_limit_a ? 0 : 1;  // 0 CV: V-SET limits the current
  if (out_a > regs_[kM0Ocp] * model_.amps_per_count) {
    regs_[kProtection] = kOcp;
    regs_[kOutput] = 0;
    wiring_.set_output(config_.axis, 0.0);
    return;
  }
  wiring_.set_output(config_.axis, out_a);
}

bool SimRidenUnit::output_on() const {
  std::lock_guard lock(mutex_);
  return regs_[kOutput] == 1;
}

double SimRidenUnit::i_set_a() const {
  std::lock_guard lock(mutex_);
  return regs_[kISet] * model_.amps_per_count;
}

long SimRidenUnit::model_id() const {
  std::lock_guard lock(mutex_);
  return regs_[kModelId];
}

long SimRidenUnit::writes() const {
  std::lock_guard lock(mutex_);
  return writes_;
}

bool SimRidenUnit::protection_tripped() const {
  std::lock_guard lock(mutex_);
  return regs_[kProtection] != 0;
}

void SimRidenUnit::set_model_id(long model_id) {
  std::lock_guard lock(mutex_);
  model_ = riden_model(model_id);
  regs_[kModelId] = static_cast<std::uint16_t>(model_id);
  apply_locked();
}

void SimRidenUnit::trip() {
  std::lock_guard lock(mutex_);
  regs_[kProtection] = kOcp;
  regs_[kOutput] = 0;
  apply_locked();
}

void SimRidenUnit::make_safe() {
  std::lock_guard lock(mutex_);
  regs_[kOutput] = 0;
  regs_[kISet] = 0;
  apply_locked();
}

}  // namespace helmcal::sim

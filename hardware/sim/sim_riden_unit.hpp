#pragma once
// One simulated Riden RD60xx bench supply (one channel, unipolar, no communication watchdog), as
// a lab of Riden units has one per coil axis, each on its own link. Modelled from the public
// register documentation, not from helmcal's preset:
//   - holding registers 0..119 as listed in Baldanos/rd6006 registers.md: 0 model id, 1-2 serial
//     number, 3 firmware, 4-5 temperature, 8 V-SET, 9 I-SET, 10 V-OUT, 11 I-OUT, 12-13 power,
//     14 V-IN, 15 keypad lock, 16 protection (1 OVP, 2 OCP), 17 CV/CC (0 CV, 1 CC), 18 output
//     enable, 19 preset; 80-83 M0 V, A, OVP, OCP;
//   - functions 03 (read holding), 06 (write single) and 16 (write multiple): what ShayBox/Riden
//     riden/riden.py and Baldanos/rd6006 (minimalmodbus write_register, function 16) use; no
//     input registers, coils or other functions are documented, so they are refused (exception 1);
//   - scales by model id (ShayBox/Riden riden/riden.py): RD6006 60060-60064 1 mA and 10 mV per
//     count; RD6006P 60065 0.1 mA and 1 mV; RD6012 60120-60129 and RD6018 60180-60189 10 mA and
//     10 mV (RD6024 60240-60249 by the family's pattern, unconfirmed, as its preset says);
//   - the output: in constant-current mode the unit drives I-SET, unless V-SET / R is lower, where
//     it runs in constant-voltage mode (register 17), which is why the operator sets V-SET high on
//     the front panel. No device-side slew is modelled: the coils' L/R (World) makes the lag.
// Writes to the registers the documentation lists as readings (0-7, 10-14, 16-17) are refused
// with exception 3 (illegal data value): the real unit's answer is not documented, and a driver
// that writes a reading is wrong either way.
#include <cstdint>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hardware/sim/coil_wiring.hpp"
#include "hardware/sim/modbus_device.hpp"

namespace helmcal::sim {

struct SimRidenConfig {
  int axis = 0;                       // the coil it drives: 0 x, 1 y, 2 z
  int unit_id = 1;                    // the factory Modbus address (Riden menu)
  long model_id = 60062;              // an RD6006 (60060-60064)
  double v_set_v = 24.0;              // V-SET as the operator left it on the front panel
  double coil_resistance_ohm = 4.0;
  double readback_noise_a = 0.0003;   // standard deviation of I-OUT before its quantisation
  double input_voltage_v = 36.0;      // V-IN: the DC adapter feeding the unit
  std::uint64_t seed = 1;
};

// What a model id means (ShayBox/Riden riden/riden.py): amperes and volts per count, the rated
// current. Unknown ids get the RD6012's scales (as that library's defaults are).
struct RidenModel {
  std::string name;
  double amps_per_count = 0.01;
  double volts_per_count = 0.01;
  double max_current_a = 12.0;
};
RidenModel riden_model(long model_id);

class SimRidenUnit : public ModbusDevice {
 public:
  static constexpr int kRegisterCount = 120;
  enum Register {
    kModelId = 0, kSerialHigh = 1, kSerialLow = 2, kFirmware = 3, kTempSign = 4, kTempC = 5,
    kVSet = 8, kISet = 9, kVOut = 10, kIOut = 11, kPowerHigh = 12, kPowerLow = 13, kVIn = 14,
    kProtection = 16, kCvCc = 17, kOutput = 18, kM0Ocp = 83,
  };
  static constexpr std::uint16_t kOcp = 2;  // register 16: over-current protection tripped

  SimRidenUnit(CoilWiring& wiring, SimRidenConfig config);

  int unit_id() const override { return config_.unit_id; }
  bool answers_function(int function_code) const override;
  int holding_count() const override { return kRegisterCount; }
  std::vector<std::uint16_t> read_holding() override;
  std::optional<std::string> check_write(int address, std::uint16_t value) const override;
  void write_holding(int address, std::uint16_t value) override;

  // --- for the simulation control and tests ---
  int axis() const { return config_.axis; }
  bool output_on() const;
  double i_set_a() const;
  long model_id() const;
  bool protection_tripped() const;  // register 16 non-zero
  long writes() const;              // register writes received so far (a refused one is none)
  // Another model answering on this link (the fault "wrong unit plugged in"): register 0 and the
  // scales change together, as they would with the other unit.
  void set_model_id(long model_id);
  // The over-current protection trips (register 16 = OCP): the output goes off, as on the unit.
  void trip();
  // Output off and I-SET 0, as the simulated lab's stop leaves it.
  void make_safe();

 private:
  void apply_locked();  // the output this state drives, to the coil

  CoilWiring& wiring_;
  const SimRidenConfig config_;
  mutable std::mutex mutex_;
  RidenModel model_;
  std::vector<std::uint16_t> regs_;
  long writes_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace helmcal::sim

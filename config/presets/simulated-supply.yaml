# Register map of the simulated supply served by `helmcal simulate` (hardware/sim/sim_supply.hpp):
# a bipolar three-channel supply on one Modbus unit. Every key: docs/modbus.md.
description: helmcal simulated supply, unit 1, holding 0-4, input 0-6, 0.1 mA per count
# Block reads: the readbacks (input 0-2) and the status bits (input 6) in one read of input 0..6,
# every register of which the simulated supply documents (docs/modbus.md).
block_reads: true
channel_defaults:
  unit_id: 1
  setpoint: {table: holding, type: int16, word_order: high_first, scale_a_per_count: 0.0001}
  readback: {table: input, type: int16, word_order: high_first, scale_a_per_count: 0.0001}
  output_enable: {table: holding, address: 3, on: 1, off: 0}   # one enable for all three channels
  status:
    table: input
    address: 6
    faults:
      0: over-current trip
      1: over-temperature
      2: interlock open
      3: watchdog expired
channels:
  x: {setpoint: {address: 0}, readback: {address: 0}}
  y: {setpoint: {address: 1}, readback: {address: 1}}
  z: {setpoint: {address: 2}, readback: {address: 2}}
# Outputs go off if no request arrives for this long: a killed helmcal leaves the coils safe.
watchdog: {table: holding, address: 4, timeout_ms: 1000, ms_per_count: 1}

# Register map of the simulated supply with `simulation.supply.polarity: relays`
# (hardware/sim/sim_supply.hpp, polarity_relays.hpp): three unipolar channels on one Modbus unit,
# each coil reversed by a polarity relay on coils 0-2 of the same unit, as a lab of unipolar bench
# supplies with a relay board has them (presets/riden-rd6006.yaml). Every key: docs/modbus.md.
description: helmcal simulated supply with polarity relays, unit 1, holding 0-4, input 0-6, coils 0-2, 0.1 mA per count
# Block reads: the readbacks (input 0-2) and the status bits (input 6) in one read of input 0..6,
# every register of which the simulated supply documents (docs/modbus.md).
block_reads: true
channel_defaults:
  unit_id: 1
  setpoint: {table: holding, type: uint16, scale_a_per_count: 0.0001}   # a magnitude: the relay gives the sign
  readback: {table: input, type: uint16, scale_a_per_count: 0.0001}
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
  x: {setpoint: {address: 0}, readback: {address: 0}, polarity: {table: coil, address: 0, reversed: 1, normal: 0}}
  y: {setpoint: {address: 1}, readback: {address: 1}, polarity: {table: coil, address: 1, reversed: 1, normal: 0}}
  z: {setpoint: {address: 2}, readback: {address: 2}, polarity: {table: coil, address: 2, reversed: 1, normal: 0}}
# Outputs go off if no request arrives for this long: a killed helmcal leaves the coils safe.
watchdog: {table: holding, address: 4, timeout_ms: 1000, ms_per_count: 1}

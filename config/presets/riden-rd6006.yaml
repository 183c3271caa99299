# Three Riden RD6006 bench supplies (one per coil axis) on one RS-485/TTL bus, plus a Modbus RTU
# relay board whose relays reverse each coil (the RD6006 is unipolar). Every key: docs/modbus.md.
#
# RD6006 holding registers used: 9 I-SET (1 mA per count), 11 I-OUT (1 mA per count),
# 16 protection status (1 = over-voltage, 2 = over-current), 18 output enable.
# Nothing else is ever written: V-SET (8) is left to the operator (set it on the front panel high
# enough for the coil current, so the unit runs in constant-current mode), and the calibration
# registers are never touched.
# Set the units' Modbus addresses to 1, 2, 3 (menu) and the relay board's to 4. Relay k (coil
# k-1) drives the reversing relay of axis x, y, z; energised = reversed.
description: three Riden RD6006 (units 1-3) and a relay board (unit 4, coils 0-2) for polarity
link:
  type: rtu
  device: /dev/ttyUSB0
  baud: 115200
  parity: N
  data_bits: 8
  stop_bits: 1
  response_timeout_ms: 300
channel_defaults:
  setpoint: {table: holding, address: 9, type: uint16, scale_a_per_count: 0.001}
  readback: {table: holding, address: 11, type: uint16, scale_a_per_count: 0.001}
  output_enable: {table: holding, address: 18, on: 1, off: 0}
  status:
    table: holding
    address: 16
    faults:
      0: over-voltage protection
      1: over-current protection
channels:
  x: {unit_id: 1, polarity: {unit_id: 4, table: coil, address: 0, reversed: 1, normal: 0}}
  y: {unit_id: 2, polarity: {unit_id: 4, table: coil, address: 1, reversed: 1, normal: 0}}
  z: {unit_id: 3, polarity: {unit_id: 4, table: coil, address: 2, reversed: 1, normal: 0}}
watchdog: null   # the RD6006 has no communication watchdog

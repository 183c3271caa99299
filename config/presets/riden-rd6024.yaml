# Three Riden RD6024 bench supplies, one per coil axis, each on its own USB serial port (the
# Riden has no RS-485 bus: its USB port is a CH340 serial adapter), plus a Modbus RTU relay board on a
# fourth port whose relays reverse each coil (the RD6024 is unipolar). Every key: docs/modbus.md.
#
# Sources (public register documentation of the Riden family):
#   Baldanos/rd6006 registers.md and rd6006/rd6006.py; ShayBox/Riden README.md (register list) and
#   riden/riden.py (model ids and scales).
# Holding registers used: 0 model id, 9 I-SET, 11 I-OUT, 16 protection (1 = OVP, 2 = OCP), 18 output
# enable (Baldanos/rd6006 registers.md; ShayBox/Riden README.md). RD6024: 10 mA per count as for the RD6012/RD6018 (ShayBox/Riden riden/riden.py). The model ids 60240-60249 follow the family's pattern (model number x 10 + variant) and are NOT confirmed by the sources above: read register 0 of your unit (mbpoll -m rtu -a 1 -0 -1 -t 4 -r 0 -b 115200 -P none /dev/ttyUSB0) and correct the range if it differs.
# Nothing else is ever written: V-SET (8) is left to the operator (set it on the front panel high
# enough for the coil current, so the unit runs in constant-current mode), and the calibration
# registers are never touched.
# Each unit keeps its factory Modbus address 1 (menu); the relay board too, on its own port. Relay
# k (coil k-1) drives the reversing relay of axis x, y, z; energised = reversed.
# Pacing: stock Riden firmware answers fewer than about 10 requests per second (slow,
# retried replies in Baldanos/rd6006 issue #19), so each unit's link is paced at 8 per second.
description: three Riden RD6024 (10 mA per count, model id 60240-60249) on links x, y, z and a relay board on link relay
links:
  x: {type: rtu, device: /dev/ttyUSB0, baud: 115200, parity: N, data_bits: 8, stop_bits: 1,
      response_timeout_ms: 300, max_requests_per_s: 8}
  y: {type: rtu, device: /dev/ttyUSB1, baud: 115200, parity: N, data_bits: 8, stop_bits: 1,
      response_timeout_ms: 300, max_requests_per_s: 8}
  z: {type: rtu, device: /dev/ttyUSB2, baud: 115200, parity: N, data_bits: 8, stop_bits: 1,
      response_timeout_ms: 300, max_requests_per_s: 8}
  # The relay board's own port: set baud and parity to the board's settings.
  relay: {type: rtu, device: /dev/ttyUSB3, baud: 9600, parity: N, data_bits: 8, stop_bits: 1, response_timeout_ms: 300}
# Block reads: I-OUT (11) and the protection status (16) come in one read of holding 11..16, as
# the register documentation's own tools poll the unit (Baldanos/rd6006 rd6006.py status() reads
# registers 0..83 at once; ShayBox/Riden README.md: update() reads 4..41 "to help with performance
# when polling"). Every register of the span is documented (V-OUT... keypad lock, registers.md).
block_reads: true
channel_defaults:
  unit_id: 1
  # Registers 1-2 hold the serial number (high word first) and 3 the firmware version, x 0.01
  # (Baldanos/rd6006 registers.md and rd6006/rd6006.py status(): "%08d" and /100): `helmcal
  # identify` reads them, and the lab config's identify: section checks the serial number.
  identify: {table: holding, address: 0, name: model id, expect: [{min: 60240, max: 60249}],
             serial_number: {address: 1}, firmware: {address: 3, scale: 0.01}}
  setpoint: {table: holding, address: 9, type: uint16, scale_a_per_count: 0.01}
  readback: {table: holding, address: 11, type: uint16, scale_a_per_count: 0.01}
  output_enable: {table: holding, address: 18, on: 1, off: 0}
  status:
    table: holding
    address: 16
    faults:
      0: over-voltage protection
      1: over-current protection
channels:
  x: {link: x, polarity: {link: relay, unit_id: 1, table: coil, address: 0, reversed: 1, normal: 0}}
  y: {link: y, polarity: {link: relay, unit_id: 1, table: coil, address: 1, reversed: 1, normal: 0}}
  z: {link: z, polarity: {link: relay, unit_id: 1, table: coil, address: 2, reversed: 1, normal: 0}}
watchdog: null   # the Riden has no communication watchdog: if helmcal dies, the unit keeps its output

# Three Riden RD6006 (one per coil axis) and a relay board behind a Modbus TCP gateway on the lab
# network: a multi-port serial-to-Modbus-TCP gateway with one TCP port per serial port (or one
# gateway per unit: then change the hosts). Registers, model ids and pacing as in riden-rd6006.yaml
# (sources cited there); for another Riden model copy that model's identify and scale_a_per_count.
# The gateway forwards each request to the unit's serial port, so the units' own pace still
# limits the link: max_requests_per_s stays at 8. Every key: docs/modbus.md.
description: three Riden RD6006 (1 mA per count, model id 60060-60064) and a relay board behind a Modbus TCP gateway
links:
  x: {type: tcp, host: 192.168.10.20, port: 5021, response_timeout_ms: 400, max_requests_per_s: 8}
  y: {type: tcp, host: 192.168.10.20, port: 5022, response_timeout_ms: 400, max_requests_per_s: 8}
  z: {type: tcp, host: 192.168.10.20, port: 5023, response_timeout_ms: 400, max_requests_per_s: 8}
  relay: {type: tcp, host: 192.168.10.20, port: 5024, response_timeout_ms: 400}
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
  identify: {table: holding, address: 0, name: model id, expect: [{min: 60060, max: 60064}],
             serial_number: {address: 1}, firmware: {address: 3, scale: 0.01}}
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
  x: {link: x, polarity: {link: relay, unit_id: 1, table: coil, address: 0, reversed: 1, normal: 0}}
  y: {link: y, polarity: {link: relay, unit_id: 1, table: coil, address: 1, reversed: 1, normal: 0}}
  z: {link: z, polarity: {link: relay, unit_id: 1, table: coil, address: 2, reversed: 1, normal: 0}}
watchdog: null

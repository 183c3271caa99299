# An example real lab: three Riden RD6006 bench supplies (one per coil axis) and a Modbus relay
# board that reverses each coil, the skCUBE's HMC5883L behind its USB serial bridge, and a
# fluxgate reference behind a second serial adapter. Copy it, then change the paths and the
# coil constants to your lab's. Every key: docs/lab-config.md.
#
# Find which serial port is which with `helmcal ports`; check the lab with
# `helmcal check --config my-lab.yaml` before a campaign.
name: example Riden lab

coils:
  # From the coil system's calibration sheet (uT/A). Off-diagonal terms may be left 0: a campaign
  # estimates the full matrix by current reversal before it sweeps.
  matrix_ut_per_a: [38.9, 39.4, 41.2]
  earth_field_max_ut: 65.0

supply:
  name: RD6006 x3 + relay board
  # Each RD6006 on its own USB port (links x, y, z), the relay board on a fourth (link relay).
  # The preset checks each unit's model id before anything is written: an RD6012 or RD6006P on a
  # port is refused, naming the preset that fits it (presets/riden-rd6012.yaml, ...).
  register_map: presets/riden-rd6006.yaml
  links:
    # Serial adapters by id, so that a replug or a reboot cannot swap the axes (`helmcal ports`
    # lists them). A CH340 without a serial number gives identical by-id names to every unit: then
    # use /dev/serial/by-path/... (one name per USB socket) instead. Two links on one port are
    # refused when the config is read.
    x: {device: /dev/serial/by-id/usb-1a86_USB_Serial-if00-port0-x-axis}
    y: {device: /dev/serial/by-id/usb-1a86_USB_Serial-if00-port0-y-axis}
    z: {device: /dev/serial/by-id/usb-1a86_USB_Serial-if00-port0-z-axis}
    relay: {device: /dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A50285BI-if00-port0, baud: 9600}
    # The preset paces each unit at 8 requests per second (stock firmware answers fewer than
    # about 10); raise max_requests_per_s only if your firmware keeps up.
    # Through a Modbus TCP gateway instead: register_map: presets/riden-tcp-gateway.yaml, and
    # give each link's host and port here.
  limits:
    max_current_a: 3.0          # per channel; keep below the coils' rating
    max_slew_a_per_s: 2.0       # the relay board must never switch under current: ramps are slow
    readback_tolerance_a: 0.01  # the RD6006 reads back in 1 mA steps
  settle_timeout_ms: 3000

sensor:
  serial:
    path: /dev/serial/by-id/usb-Arduino__www.arduino.cc__0043_9563533313735150D1E1-if00
    baud: 115200
  gain_lsb_per_gauss: 1090
  rate_hz: 75
  averaging: 1
  axis_order: [x, z, y]         # the bridge forwards the chip's registers as read: X, Z, Y
  open_timeout_ms: 3000         # the Arduino resets when the port opens

reference:
  serial:
    path: /dev/serial/by-id/usb-Prolific_Technology_Inc._USB-Serial_Controller-if00-port0
    baud: 9600
  # A fluxgate that prints "X:  12345.6 Y: -234.5 Z: 43210.0" in nT when polled with "D".
  format: regex
  regex: 'X:\s*(-?[0-9.]+)\s+Y:\s*(-?[0-9.]+)\s+Z:\s*(-?[0-9.]+)'
  checksum: false
  unit: nT
  identify_command: ""
  query: "D"
  query_period_ms: 100
  rate_hz: 10

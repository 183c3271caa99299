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
    # Serial adapters by USB socket (/dev/serial/by-path/...), so that a replug or a reboot cannot
    # swap the axes: the Riden's CH340 has no serial number, so its /dev/serial/by-id/ names are
    # the same for every unit and cannot tell them apart. `helmcal ports` lists each port's by-path
    # and by-id names; `helmcal identify --config my-lab.yaml` reads each unit's serial number
    # through its link, for the identify: section below (docs/bring-up.md). The names here are one
    # PC's sockets: replace them with yours. Two links on one port are refused when the config is
    # read, and so is a port that the sensor or the reference also names.
    x: {device: "/dev/serial/by-path/pci-0000:00:14.0-usb-0:1:1.0-port0"}
    y: {device: "/dev/serial/by-path/pci-0000:00:14.0-usb-0:2:1.0-port0"}
    z: {device: "/dev/serial/by-path/pci-0000:00:14.0-usb-0:3:1.0-port0"}
    # The relay board's address and baud are set on the board (docs/bring-up.md); 9600 8N1 here.
    relay: {device: "/dev/serial/by-path/pci-0000:00:14.0-usb-0:4:1.0-port0", baud: 9600}
    # The preset paces each unit at 8 requests per second (stock firmware answers fewer than
    # about 10); raise max_requests_per_s only if your firmware keeps up.
    # Through a Modbus TCP gateway instead: register_map: presets/riden-tcp-gateway.yaml, and
    # give each link's host and port here.
  limits:
    # Per channel. The shipped procedures sweep 60 uT over an ambient field up to
    # coils.earth_field_max_ut, which needs up to (60 + 65) uT / 38.9 uT/A = 3.21 A on x
    # (`helmcal validate procedures/quick-check.yaml --config my-lab.yaml` does the arithmetic).
    # 4 A is within the RD6006's 6 A; it must also be within your coils' continuous rating (their
    # data sheet): if the coils take less, lower it and lower earth_field_max_ut to your lab's
    # measured field plus a margin (`helmcal field`), or sweep a smaller field.
    max_current_a: 4.0
    max_slew_a_per_s: 2.0       # the relay board must never switch under current: ramps are slow
    readback_tolerance_a: 0.01  # the RD6006 reads back in 1 mA steps
  settle_timeout_ms: 3000

sensor:
  serial:
    # A Nano clone's CH340 has no serial number either, so by-path too (an adapter with one,
    # a genuine FTDI or Uno, has a unique /dev/serial/by-id/ name that may be used instead).
    path: /dev/serial/by-path/pci-0000:00:14.0-usb-0:5:1.0-port0
    baud: 115200
  gain_lsb_per_gauss: 1090
  rate_hz: 75
  averaging: 1
  axis_order: [x, z, y]         # the bridge forwards the chip's registers as read: X, Z, Y
  open_timeout_ms: 3000         # the Arduino resets when the port opens

reference:
  serial:
    path: /dev/serial/by-path/pci-0000:00:14.0-usb-0:6:1.0-port0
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

# The simulated lab with two magnetometers under calibration, as a satellite often flies them: an
# HMC5883L behind its bridge on the ADCS board at the coil centre, and a PNI RM3100 behind a
# microcontroller on a short boom 8 cm up the satellite's +Z axis, streaming lines in nT. One
# campaign calibrates both. Every top-level key: docs/lab-config.md; the simulation: section:
# docs/simulation.md; the RM3100's line format: docs/protocols.md.
#
# As in config/simulated.yaml the endpoints (supply.link host/port, the serial paths) are
# placeholders the simulator fills in. `helmcal simulate --config config/simulated-two-sensors.yaml
# --write-config lab.yaml` writes a config with the real ones.

name: simulated lab, two sensors

# Nominal coil constants, as a lab would know them from its coil data sheet. The simulated
# world's true matrix (simulation.world) differs slightly, with cross-coupling, so that a dry
# run exercises the coil-matrix estimate against a truth it does not know.
coils:
  matrix_ut_per_a: [40.0, 40.0, 40.0]
  earth_field_max_ut: 55.0   # margin over the simulated |E| = 47.9 uT; (60 + 55) uT / 40 uT/A = 2.9 A < 3.0 A
  # A square cage, each pair near its Helmholtz spacing (0.5445 side). At the boom's 8 cm the
  # field departs from the centre field by up to ~790 ppm (calibration/coil_field.hpp): the
  # simulated world takes this geometry as its truth.
  geometry: {shape: square, size_m: [1.0, 0.95, 0.9], spacing_m: [0.545, 0.52, 0.49]}

supply:
  name: simulated coil supply
  register_map: presets/simulated-supply.yaml
  link:
    type: tcp
    host: 127.0.0.1
    port: 1502                 # placeholder: the simulator listens on a free port
    response_timeout_ms: 200
    retries: 2
  # For the campaign-time prediction only: the last ramp step (<= 0.4 A) at the simulated
  # supply's 50 A/s takes 8 ms, then the coils' L/R of 5 ms needs ~15 ms (ln 20 time constants)
  # to come within the 5 mA tolerance.
  readback_settle_ms: 25
  limits:
    max_current_a: 3.0         # 60 uT against a 48 uT Earth field needs up to ~2.7 A
    max_slew_a_per_s: 20.0
    readback_tolerance_a: 0.005

sensors:
  adcs:                        # the primary: its calibration is the run's calibration.json
    type: hmc5883l_bridge
    serial: {path: simulated}  # placeholder: the simulator's pseudo-terminal
    gain_lsb_per_gauss: 1090
    rate_hz: 75
    averaging: 1
    open_timeout_ms: 1000
    position_m: [0.0, 0.0, 0.0]
    mounting: ADCS board at the coil centre
  boom:
    type: line                 # the RM3100 line format of docs/protocols.md
    serial: {path: simulated}  # placeholder: the simulator's pseudo-terminal
    tag: M
    unit: nT
    fields: [1, 2, 3]
    field_count: 4
    checksum: true
    # The RM3100 measures three axes at up to about 147 Hz at cycle count 200 (its user manual,
    # Table 3-1: 440 Hz single-axis): the microcontroller polls it at 100 Hz, so this sensor is
    # never the slower of the two at a point.
    rate_hz: 100
    open_timeout_ms: 1000
    position_m: [0.0, 0.0, 0.08]
    mounting: RM3100 on the +Z boom, 8 cm from the centre

reference:
  serial: {path: simulated}    # placeholder: the simulator's pseudo-terminal
  open_timeout_ms: 1000

simulation:
  bind: 127.0.0.1              # loopback only; `helmcal simulate --bind` changes it
  modbus_port: 0               # 0: a free port
  control_port: 0
  world:
    # True K (uT/A): row i is the field along coil axis i per ampere in coils x, y, z.
    coil_matrix_ut_per_a:
      - [40.30, 0.35, -0.20]
      - [-0.25, 39.60, 0.30]
      - [0.15, -0.30, 40.80]
    earth_field_ut: [20.0, 1.5, 43.5]   # |E| = 47.9 uT
    coil_time_constant_s: 0.005         # L/R: the field settles within ~25 ms of a step
    orientation: initial
  supply:
    max_current_a: 3.2         # the device refuses setpoints beyond this
    slew_a_per_s: 50
    readback_noise_a: 0.0002
    trip_current_a: 3.25       # output beyond this trips status bit 0
    coil_resistance_ohm: 4.0
    seed: 1
  sensors:
    adcs:
      type: hmc5883l_bridge
      # Truth: the paper's Table I inverse model at 60 uT, 0.15 uT noise per axis; the board sits
      # 1.0 deg about x off the fixture's axes.
      truth: paper_table1
      mounting_rotation_deg: [1.0, 0.0, 0.0]
      truth_field_ut: 60
      noise_ut: 0.15
      rate_hz: 75
      gain_lsb_per_gauss: 1090
      seed: 1
      faults: {garbage_probability: 0, partial_probability: 0, stalled: false, unplugged: false, overflow: false}
    boom:
      type: line
      # A different part, with smaller errors than the HMC5883L's; mounted -2.5 deg about y, and
      # in truth a few mm from where the lab config says (a position measured with a ruler).
      truth:
        C: [0.0010, 0.0030, 0.0012]
        B: [0.9870, 1.0420, 0.9650]
        A: [0.0850, -0.1200, 0.0400]
        O_yx: -0.0210
        O_zy: 0.0340
        O_zx: 0.0080
      mounting_rotation_deg: [0.0, -2.5, 0.0]
      position_m: [0.002, -0.001, 0.081]
      truth_field_ut: 60
      noise_ut: 0.015          # the RM3100's ~15 nT at cycle count 200
      cycle_count: 200
      rate_hz: 100
      seed: 5
      faults: {garbage_probability: 0, partial_probability: 0, stalled: false, unplugged: false}
  reference:
    offset_ut: [0.2, -0.15, 0.1]   # the reference's own error: the residual the paper discusses
    noise_ut: 0.01
    rate_hz: 20
    seed: 2
    faults: {garbage_probability: 0, partial_probability: 0, stalled: false, unplugged: false}
  faults:
    modbus: {drop_probability: 0, late_probability: 0, late_ms: 0, exception_probability: 0}

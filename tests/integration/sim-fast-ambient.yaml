# tests/integration/sim-fast.yaml with a monitor magnetometer 0.28 m from the centre (its own
# coil matrix, through the square cage's geometry) and an ambient field that steps by 0.45 uT for
# 1 s of every 2 s from 3 s on: the d(t) recorded beside each point must show exactly that.
name: simulated lab with a monitor and a moving ambient field (fast, for tests)

# Nominal coil constants, as a lab would know them from its coil data sheet. The simulated
# world's true matrix (simulation.world) differs slightly, with cross-coupling, so that a dry
# run exercises the coil-matrix estimate against a truth it does not know.
coils:
  matrix_ut_per_a: [40.0, 40.0, 40.0]
  earth_field_max_ut: 55.0   # margin over the simulated |E| = 47.9 uT; (60 + 55) uT / 40 uT/A = 2.9 A < 3.0 A
  geometry: {shape: square, size_m: [1.0, 0.95, 0.9], spacing_m: [0.545, 0.52, 0.49]}

supply:
  name: simulated coil supply
  register_map: ../../config/presets/simulated-supply.yaml
  link:
    type: tcp
    host: 127.0.0.1
    port: 1502                 # placeholder: the simulator listens on a free port
    response_timeout_ms: 200
    retries: 2
  limits:
    max_current_a: 3.0         # 60 uT against a 48 uT Earth field needs up to ~2.7 A
    max_slew_a_per_s: 100.0
    readback_tolerance_a: 0.005

sensor:
  serial: {path: simulated}    # placeholder: the simulator's pseudo-terminal
  gain_lsb_per_gauss: 1090
  rate_hz: 500
  averaging: 1
  open_timeout_ms: 1000

reference:
  serial: {path: simulated}    # placeholder: the simulator's pseudo-terminal
  open_timeout_ms: 1000

monitor:
  serial: {path: simulated}    # placeholder: the simulator's pseudo-terminal
  tag: F
  rate_hz: 100
  open_timeout_ms: 1000
  position_m: [0.22, 0.0, -0.18]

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
    slew_a_per_s: 200
    readback_noise_a: 0.0002
    trip_current_a: 3.25       # output beyond this trips status bit 0
    coil_resistance_ohm: 4.0
    seed: 1
  sensor:
    # Truth: the paper's Table I inverse model at 60 uT (the default), 0.15 uT noise per axis.
    truth_field_ut: 60
    noise_ut: 0.02
    rate_hz: 500
    gain_lsb_per_gauss: 1090
    seed: 1
    faults: {garbage_probability: 0, partial_probability: 0, stalled: false, unplugged: false, overflow: false}
  reference:
    offset_ut: [2.4, -1.8, 1.2]   # the reference's own error: the residual the paper discusses (large, so its e/3 stands out)
    noise_ut: 0.01
    rate_hz: 500
    seed: 2
    faults: {garbage_probability: 0, partial_probability: 0, stalled: false, unplugged: false}
  monitor:
    noise_ut: 0.001
    rate_hz: 100
  # A step of 0.45 uT for 1 s of every 2 s from 3 s on, no ramp: d(t) is the step's or zero.
  ambient:
    steps:
      - {at_s: 3.0, for_s: 1.0, every_s: 2.0, ut: [0.0, 0.27, 0.36]}
  faults:
    modbus: {drop_probability: 0, late_probability: 0, late_ms: 0, exception_probability: 0}

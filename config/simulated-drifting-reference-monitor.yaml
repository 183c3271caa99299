# The drifting simulated lab of config/simulated-drifting.yaml with no monitor magnetometer of its
# own: the reference is the monitor (monitor: use: reference). The earth_field step estimates E and
# K with it at the centre, then the simulated operator moves it to its monitoring place and the
# reversals run again there for E_m and K_m (docs/ambient.md, "The reference as the monitor").
name: simulated drifting lab, the reference as the monitor

# Nominal coil constants, as a lab would know them from its coil data sheet. The simulated
# world's true matrix (simulation.world) differs slightly, with cross-coupling, so that a dry
# run exercises the coil-matrix estimate against a truth it does not know.
coils:
  matrix_ut_per_a: [40.0, 40.0, 40.0]
  earth_field_max_ut: 55.0   # margin over the simulated |E| = 47.9 uT; (60 + 55) uT / 40 uT/A = 2.9 A < 3.0 A
  # The pairs' shapes: the monitor off the centre sees its own coil matrix K_m (Biot-Savart).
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

sensor:
  serial: {path: simulated}    # placeholder: the simulator's pseudo-terminal
  gain_lsb_per_gauss: 1090
  rate_hz: 75
  averaging: 1
  open_timeout_ms: 1000

reference:
  serial: {path: simulated}    # placeholder: the simulator's pseudo-terminal
  open_timeout_ms: 1000

# No second magnetometer: the reference, moved here after the Earth-field estimate, stays for the
# rest of the campaign.
monitor:
  use: reference
  position_m: [0.22, 0.0, -0.18]
  note: the reference, on the cage frame below the fixture on the +x side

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
  sensor:
    # Truth: the paper's Table I inverse model at 60 uT (the default), 0.15 uT noise per axis.
    truth_field_ut: 60
    noise_ut: 0.15
    rate_hz: 75
    gain_lsb_per_gauss: 1090
    seed: 1
    faults: {garbage_probability: 0, partial_probability: 0, stalled: false, unplugged: false, overflow: false}
  reference:
    offset_ut: [0.2, -0.15, 0.1]   # the reference's own error: the residual the paper discusses
    noise_ut: 0.01
    rate_hz: 20
    seed: 2
    faults: {garbage_probability: 0, partial_probability: 0, stalled: false, unplugged: false}
  # The ambient field's change, uniform over the cage (its sources are metres away).
  ambient:
    drift_ut_per_min: [0.06, 0.0, 0.08]           # |.| = 0.1 uT per minute
    steps:
      - {at_s: 60, for_s: 30, every_s: 90, ut: [0.0, 0.27, 0.36]}   # |.| = 0.45 uT, a lift
    noise_ut: 0
  faults:
    modbus: {drop_probability: 0, late_probability: 0, late_ms: 0, exception_probability: 0}

# The paper's three-orientation campaign for a satellite with two magnetometers, both calibrated
# in the same sweeps: each sweep point samples every sensor in the same settled window. Each
# sensor gets its scalar and vector fit (sensors/NAME/), and their rotation against each other is
# in alignment.json and alignment.h. On the simulated lab with two sensors:
#   helmcal run procedures/two-sensors.yaml --config config/simulated-two-sensors.yaml --yes
# The first sensor is the primary: its calibration is also the run's calibration.json.
# docs/multi-sensor.md has the figures.
metadata:
  name: two-sensors
  satellite: skCUBE
  sensor: HMC5883L and boom magnetometer
  operator: ""

sensors:
  adcs: {}
  boom: {}

steps:
  - check
  - earth_field:
      current_a: 0.5
      samples: 8
      settle_s: 0.05
      verify_ut: [[0, 0, 0], [30, 0, 0], [0, 30, 0], [0, 0, 30]]
      max_error_ut: 0.5
  - prompt:
      message: "Take the reference magnetometer out and mount the satellite in its initial position"
      orientation: initial
  - self_test
  - sweep: {orientation: initial, points: 200, field_ut: 60, samples: 4, settle_s: 0.03}
  - prompt:
      message: "Turn the satellite 180 deg about z"
      orientation: z180
  - sweep: {orientation: z180, flip: [x, y], points: 200, field_ut: 60, samples: 4, settle_s: 0.03}
  - prompt:
      message: "Turn the satellite back, then 180 deg about y"
      orientation: y180
  - sweep: {orientation: y180, flip: [x, z], points: 200, field_ut: 60, samples: 4, settle_s: 0.03}
  - zero
  - combine: {use: three_orientation_average, joint_fit: true}
  - calibrate: {solver: lm, method: all}

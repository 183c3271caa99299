# The paper's pre-flight campaign (Kliment et al., Acta Phys. Pol. A 131, 1129): the Earth field by
# reversed currents, then 200 field vectors of 60 uT over the sphere in three fixture positions
# (initial, 180 deg about z with x,y flipped, 180 deg about y with x,z flipped), the paper's
# average of the three, and the calibration. Reference of every key: docs/procedures.md.
metadata:
  name: skcube-preflight
  satellite: skCUBE
  sensor: HMC5883L
  operator: ""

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
  - calibrate: {solver: lm}

# A short campaign for demos and tests: the whole chain (Earth field, four orientations, combine,
# calibrate) with 24 points of 1 sample each and no settle time. Not a calibration to fly with.
metadata:
  name: quick-check
  satellite: demo
  sensor: HMC5883L

steps:
  - check
  - earth_field: {current_a: 0.5, samples: 4, settle_s: 0.0, verify_ut: [[0, 0, 0], [30, 0, 0]]}
  - prompt: {message: "Mount the satellite in its initial position", orientation: initial}
  - sweep: {orientation: initial, points: 24, samples: 1, settle_s: 0}
  - prompt: {message: "Turn the satellite 180 deg about z", orientation: z180}
  - sweep: {orientation: z180, points: 24, samples: 1, settle_s: 0}
  - prompt: {message: "Turn the satellite back, then 180 deg about y", orientation: y180}
  - sweep: {orientation: y180, points: 24, samples: 1, settle_s: 0}
  - prompt: {message: "Turn the satellite back, then 180 deg about x", orientation: x180}
  - sweep: {orientation: x180, points: 24, samples: 1, settle_s: 0}
  - combine: {use: three_orientation_average}
  - calibrate

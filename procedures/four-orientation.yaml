# The paper's campaign plus a fourth position, 180 deg about x (y,z flipped): the four rotations
# sum to zero, so their average cancels the residual field the reference's offset leaves, where
# the paper's three leave a third of it (docs/calibration.md, "Joint fit over orientations").
# combine.json compares both and the joint fit.
metadata:
  name: four-orientation
  satellite: skCUBE
  sensor: HMC5883L

steps:
  - check
  - earth_field: {current_a: 0.5, samples: 8, settle_s: 0.05}
  - prompt: {message: "Mount the satellite in its initial position", orientation: initial}
  - sweep: {orientation: initial, points: 200, field_ut: 60, samples: 4, settle_s: 0.03}
  - prompt: {message: "Turn the satellite 180 deg about z", orientation: z180}
  - sweep: {orientation: z180, flip: [x, y], points: 200, field_ut: 60, samples: 4, settle_s: 0.03}
  - prompt: {message: "Turn the satellite back, then 180 deg about y", orientation: y180}
  - sweep: {orientation: y180, flip: [x, z], points: 200, field_ut: 60, samples: 4, settle_s: 0.03}
  - prompt: {message: "Turn the satellite back, then 180 deg about x", orientation: x180}
  - sweep: {orientation: x180, flip: [y, z], points: 200, field_ut: 60, samples: 4, settle_s: 0.03}
  - zero
  - combine: {use: four_orientation_average, joint_fit: true}
  - calibrate: {solver: lm}

# Only the Earth-field and coil-matrix estimate with its verification: run it after moving the
# coils or the lab furniture, and compare earth_field.json with the last one.
metadata:
  name: earth-field
  sensor: reference

steps:
  - check
  - earth_field:
      current_a: 0.5
      samples: 16
      settle_s: 0.05
      verify_ut: [[0, 0, 0], [60, 0, 0], [0, 60, 0], [0, 0, 60], [-30, -30, -30]]
      max_error_ut: 0.5
  - zero

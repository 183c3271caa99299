metadata: {name: bad}
steps:
  - earth_field: {verify_ut: [[0, 0, 0], [1, 2]]}

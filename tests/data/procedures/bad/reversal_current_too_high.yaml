metadata: {name: bad}
steps:
  - earth_field: {current_a: 5}

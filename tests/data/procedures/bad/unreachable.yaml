metadata: {name: bad}
steps:
  - earth_field: {samples: 2}
  - sweep: {field_ut: 100}

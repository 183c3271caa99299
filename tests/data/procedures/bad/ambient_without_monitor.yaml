metadata: {name: bad}
ambient: {mode: watch}
steps:
  - earth_field: {samples: 2}
  - sweep: {}

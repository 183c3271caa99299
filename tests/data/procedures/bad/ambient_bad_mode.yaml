metadata: {name: bad}
ambient: {mode: cancel}
steps:
  - earth_field: {samples: 2}

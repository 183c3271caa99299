metadata: {name: bad}
ambient: {mode: correct}
steps:
  - earth_field: {samples: 2}

metadata: {name: bad}
sensors: [sensor, sensor]
steps:
  - check: {}

metadata: {name: bad}
sensors: {sensor: {}, boom: {optional: true}}
steps:
  - check: {}

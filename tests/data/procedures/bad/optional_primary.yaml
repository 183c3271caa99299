metadata: {name: bad}
sensors: {boom: {optional: true}, sensor: {}}
steps:
  - check: {}

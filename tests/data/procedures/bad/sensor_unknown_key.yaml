metadata: {name: bad}
sensors: {sensor: {optional: yes, spare: 1}}
steps:
  - check: {}

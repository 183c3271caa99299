metadata: {name: bad}
steps:
  - sweep: {points: 20}
  - earth_field

metadata: {name: bad}
steps:
  - earth_field: {samples: 2}
  - sweeep: {points: 20}

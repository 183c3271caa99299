metadata: {name: bad}
steps:
  - earth_field: {samples: 2}
  - sweep: {points: 20}
  - sweep: {points: 20}

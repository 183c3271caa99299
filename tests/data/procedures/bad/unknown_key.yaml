metadata: {name: bad}
steps:
  - earth_field: {samples: 2}
  - sweep: {pionts: 20}

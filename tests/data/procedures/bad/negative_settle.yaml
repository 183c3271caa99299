metadata: {name: bad}
steps:
  - earth_field: {samples: 2}
  - sweep: {settle_s: -1}

metadata: {name: bad}
steps:
  - earth_field: {samples: 2}
  - wait: {reason: let the coils cool}

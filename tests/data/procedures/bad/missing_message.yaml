metadata: {name: bad}
steps:
  - earth_field: {samples: 2}
  - prompt: {orientation: z180}

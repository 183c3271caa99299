metadata: {name: bad}
steps:
  - earth_field: {samples: 2}
  - prompt: {message: turn it, orientation: z180}
  - sweep: {orientation: z180, flip: [x, z]}

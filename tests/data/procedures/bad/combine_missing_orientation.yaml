metadata: {name: bad}
steps:
  - earth_field: {samples: 2}
  - sweep: {points: 20}
  - prompt: {message: z, orientation: z180}
  - sweep: {orientation: z180, points: 20}
  - prompt: {message: y, orientation: y180}
  - sweep: {orientation: y180, points: 20}
  - combine: {use: four_orientation_average}

metadata: {satellite: skCUBE}
steps: [check]

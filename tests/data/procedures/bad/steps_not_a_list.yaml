metadata: {name: bad}
steps: check

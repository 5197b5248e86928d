name: x
bounds: [0, 0, 10, 10]
obstacles:
  - {x: 1, y: 1, r: .nan}

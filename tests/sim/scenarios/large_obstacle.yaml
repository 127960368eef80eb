# One 1 m disc straight between start and goal, head-on and symmetric.
start: [-2.2, 0.0, 0.0]
goal: [2.2, 0.0, 0.0]
obstacles:
  - {x: 0.0, y: 0.0, radius: 1.0}

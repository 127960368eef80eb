# The robot starts 0.25 m from a 1 m disc, heading straight at its centre; the goal is behind it.
start: [-1.25, 0.0, 0.0]
goal: [2.2, 0.0, 0.0]
obstacles:
  - {x: 0.0, y: 0.0, radius: 1.0}

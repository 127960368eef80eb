# Showcase 1: the straight line from start to goal runs through the large
# obstacle at the origin; the pilot has to be guided around it and past the
# neighbours on either side.
start: [-2.0, 0.0, 0.0]
goal: [2.0, 0.2, 0.0]
obstacles:
  - {x: 0.0, y: 0.05, radius: 0.45}
  - {x: 1.05, y: -0.75, radius: 0.3}
  - {x: -0.9, y: 0.95, radius: 0.35}
  - {x: 1.25, y: 1.05, radius: 0.3}
  - {x: -1.1, y: -0.9, radius: 0.25}
arena: {xmin: -2.5, xmax: 2.5, ymin: -2.5, ymax: 2.5}

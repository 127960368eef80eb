# Showcase 2: a diagonal run whose straight line clips three obstacles in a
# row, so the guidance has to weave left and right (cf. the paper's Fig. 5b).
start: [-2.1, -2.0, 0.785]
goal: [2.0, 2.1, 0.785]
obstacles:
  - {x: -1.0, y: -0.95, radius: 0.35}
  - {x: 0.1, y: 0.05, radius: 0.4}
  - {x: 1.05, y: 1.1, radius: 0.3}
  - {x: -1.3, y: 0.8, radius: 0.3}
  - {x: 1.0, y: -1.0, radius: 0.4}
arena: {xmin: -2.5, xmax: 2.5, ymin: -2.5, ymax: 2.5}

{robot: 1}: 2
robot:
  [a, b]: 1

# Two discs with a 0.16 m gap, narrower than the robot (0.18 m), straight ahead of the start;
# the goal lies beyond them.
start: [-2.1702444230035742, -1.1012013685840616, -0.35013935537144036]
goal: [1.8257200243796117, -0.26520665399450527, -1.3510894583146036]
obstacles:
  - {x: -1.3730745368939354, y: -0.79712777011899316, radius: 0.43656862060798524}
  - {x: -1.6971924672710523, y: -1.5404926344460714, radius: 0.21380705458333116}
arena: {xmin: -2.5, xmax: 2.5, ymin: -2.5, ymax: 2.5}

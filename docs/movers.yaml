# The movers table of docs/safety.md: one person crossing the start-goal line at each walking speed, both
# plants, configs/paper.yaml (speed limit on) and the guidance alone.
#   conav sweep --config configs/paper.yaml --variants docs/movers.yaml --trials 1000 --out out/movers
#   python3 scripts/baselines_table.py out/movers
speed:
  "0.3": {protocol.movers: 1, protocol.mover_speed: 0.3}
  "0.6": {protocol.movers: 1, protocol.mover_speed: 0.6}
  "1.0": {protocol.movers: 1, protocol.mover_speed: 1.0}
supervisor:
  "on": {supervisor.mode: speed_limit}
  "off": {supervisor.mode: "off"}
plant:
  kinematic: {plant: kinematic}
  mujoco: {plant: mujoco}

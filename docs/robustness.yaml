# The robustness table of docs/safety.md: condition x operator preset x plant, goal switches off and on.
#   conav sweep --config configs/paper.yaml --variants docs/robustness.yaml --set sim.timeout=15 \
#     --conditions proposed,cbf,collision-only --trials 1000 --out out/robustness
#   python3 scripts/baselines_table.py out/robustness
# `operator`, `plant` and `trials` name the cell (docs/batch.md): kinematic cells run --trials (1000),
# MuJoCo cells 200. The supervisor is configs/paper.yaml's (speed_limit).
preset:
  expert: {operator: stylus, stylus.preset: expert}
  novice: {operator: stylus, stylus.preset: novice}
  distracted: {operator: stylus, stylus.preset: distracted}
  adversarial: {operator: stylus, stylus.preset: adversarial}
switches:
  "off": {protocol.goal_switch_probability: 0}
  "on": {protocol.goal_switch_probability: 1}
plant:
  kinematic: {plant: kinematic}
  mujoco: {plant: mujoco, trials: 200}

# `conav sweep --variants docs/ablation.yaml`: the ablation of docs/paper.md.
# Base: configs/paper-exact.yaml. Axis `latency`: without and with the paper's
# lab (configs/lab.yaml's latency section). Axis `departures`: the paper's
# method, each of conav's departures switched on alone, then all of them
# (which is configs/paper.yaml, a test keeps it so).
latency:
  none: {}
  lab: {latency.plan_min: 0.3, latency.plan_max: 0.6, latency.force_rate: 350, latency.pose_delay: 0.01,
        latency.pose_rate: 120, latency.pose_noise: 0.0005, latency.pose_noise_theta: 0.005,
        latency.pose_dropout: 0.01, latency.command_delay: 0.02, latency.command_rate: 100}
departures:
  paper-exact: {}
  angular_gain: {guidance.angular_gain: 12}
  c_min: {guidance.c_min: 0.1}
  fc_reference: {guidance.fc_reference: stopping_point}
  fc_lead_time: {guidance.fc_reference: stopping_point, guidance.fc_lead_time: 0.2}
  fc_merge_gap: {guidance.fc_merge_gap: 0.4}
  fc_combine: {guidance.fc_combine: sum}
  fc_point: {guidance.fc_point: lookahead}
  fc_tangential: {guidance.fc_tangential: 0.1}
  path_comparison: {guidance.path_comparison: remaining}
  new_path_offer: {guidance.new_path_offer: once}
  optimality_gap: {planner.optimality_gap: 0.02}
  search_area: {planner.search_area: cover}
  edge_cost: {planner.edge_cost: arc_length}
  direct_first: {planner.direct_first: on}
  start_relaxation: {planner.start_relaxation: on}
  goal_extension_test: {planner.goal_extension_test: inflated}
  supervisor: {supervisor.mode: speed_limit}
  all: {guidance.angular_gain: 12, guidance.c_min: 0.1, guidance.fc_reference: stopping_point,
        guidance.fc_lead_time: 0.2, guidance.fc_merge_gap: 0.4, guidance.fc_combine: sum,
        guidance.fc_point: lookahead, guidance.fc_tangential: 0.1, guidance.path_comparison: remaining,
        guidance.new_path_offer: once, planner.optimality_gap: 0.02, planner.search_area: cover,
        planner.edge_cost: arc_length, planner.direct_first: on, planner.start_relaxation: on,
        planner.goal_extension_test: inflated, planner.infeasibility_check: on, supervisor.mode: speed_limit,
        planner.time_budget: 0.01}

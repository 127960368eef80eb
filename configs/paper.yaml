# conav's recommended parameters for the paper's Section VI-A experiments
# ("Reactive and Safe Co-Navigation with Haptic Guidance", IROS 2023).
# One comment per key: "paper:" marks the paper's own value, otherwise the
# reason in a phrase. docs/parameters.md has every key's meaning, unit and
# evidence; docs/paper.md every departure from the paper and its effect.
#   conav validate --config configs/paper.yaml

control_law:
  k_phi: 6.0        # paper (eq. 5)
  k_delta: 3.0      # paper (eq. 5)
  beta: 0.4         # speed reduction with curvature, as in Park and Kuipers' implementations
  lambda: 2.0       # its exponent, the same source

profile:  # the robot MuJoCo builds, configs/robots/paper-unit.yaml inline: the Jetbot at the pilot's unit speed (docs/physics.md)
  name: paper-unit
  chassis_mass: 1.0       # kg: Jetson Nano, battery, motors and deck (the Jetbot's ~1 kg)
  chassis_length: 0.11    # m: the chassis as a uniform box, x in [-0.075, 0.035] about the axle
  chassis_width: 0.09     # m: between the wheels
  chassis_height: 0.05    # m: z in [-0.005, 0.045] about the axle
  chassis_x: -0.02        # m: its centre (and centre of mass) 2 cm behind the axle, toward the caster
  chassis_z: 0.02         # m: 2 cm above the axle, 5 cm above the floor
  wheel_radius: 0.03      # m: 60 mm wheels
  track: 0.1125           # m: between the wheels' centre planes
  wheel_mass: 0.2         # kg: each wheel with its share of the gear motor
  wheel_armature: 0.0001  # kg m^2: reflected gearbox inertia; keeps the wheel well conditioned at dt = 1 ms
  tyre_friction: 1.0      # rubber on a floor
  caster_radius: 0.0127   # m: a 1-inch ball caster
  caster_x: -0.065        # m: behind the axle
  caster_mass: 0.01       # kg
  caster_friction: 0.0    # a free-rolling ball: a frictionless contact
  no_load_speed: 33.0     # rad/s: the unit speed, 1.0 m/s / 0.03 m (a convention, not the motor's figure)
  stall_torque: 0.08      # N m: a TT gear motor's stall torque at the wheel
  servo_kv: 0.1           # N m s/rad: a stiff wheel speed servo, ~7 ms time constant
  command_rate: 1000.0    # Hz: a new wheel command every physics step (sim.dt = 1 ms)
  braking: 3.9            # m/s^2: harder braking tips the robot onto its nose (g x 0.02 / 0.05); robot.a_max = 2.5 stays below

robot:
  radius: 0.09      # the Jetbot's footprint circle
  v_max: 1.0        # the pilot's unit speed; about the Jetbot's top speed
  a_max: 2.5        # the Jetbot's braking (its motors give 2.6 m/s^2); t_ahead = 0.4 s
  w_max: 10.0       # the Jetbot's turn rate at full opposite wheel speeds

guidance:
  k: 3.0            # paper (eq. 2)
  lambda_a: 0.4     # paper (eq. 6)
  c_min: 0.1        # f_o's dead band: about R either side of the path
  c_max: 0.30       # full f_o once the robot is clear of the path by twice its width
  c_act: 1.0        # paths more than a second of travel away are ignored
  detection_radius: 1.5   # covers q_g and f_c's reach (lead and braking included)
  angular_gain: 12.0      # f_w = F.n / l, l = 0.083 m: the point l ahead moves by q_u + F
  path_irrelevance: 0.5   # five replans of travel
  fc_reference: stopping_point  # f_c from where the robot would stop (paper: nearest)
  fc_lead_time: 0.2       # ... if the person reacted 0.2 s late (paper: 0)
  fc_merge_gap: 0.4       # gaps the planner cannot use are closed for f_c too (paper: 0, off)
  fc_merge_channel: 0.0   # 0.512: channels too narrow for the summed f_c closed unless the path leads through (docs/safety.md)
  fc_combine: sum         # every obstacle pushes, clipped to eq. 6's largest magnitude (paper: single)
  fc_point: lookahead     # f_c measured at the point l ahead of the axle (paper: centre)
  fc_tangential: 0.1      # a robot stalled in front of an obstacle is turned aside (paper: 0)
  fc_sum_floor: off       # nearest: the sum never weaker along the nearest edge than eq. 6 on it alone
  path_comparison: remaining  # Alg. 2 line 1 compares what is left of P and P_new ahead (paper: total)
  new_path_offer: once        # a declined P_new is dropped (paper: until_taken)

planner:
  lambda_sf_obs: 0.20     # > v_max dt + R = 0.091 (Section III), with room for C_min
  epsilon: 1.0            # room to pass the protocol's largest obstacle beside the line
  psi: 1.5707963267948966 # +-90 deg: enough to swing around an obstacle, never reverse
  goal_extension_step: 0.1  # Delta: 0.1 m per step at unit speed
  max_t_ahead: 4.0        # stop extending past the detection radius
  iterations: 600         # deterministic schedule: a few ms per plan
  time_budget: 0.010      # real-time schedule: 10 ms per plan
  optimality_gap: 0.02    # stop once within 2 % of the straight line to q_g
  refine_iterations: 0    # 0: refine for the whole budget once a path is found (RRT*; 50: docs/parameters.md)
  goal_bias: 0.1          # the usual RRT* goal bias
  goal_tolerance: 0.05    # a path ends within 5 cm of q_g
  goal_heading_tolerance: 1.5707963267948966  # q_g's heading is only a guess
  max_edge_length: 0.6    # steering rollouts up to 0.6 m
  rollout_step: 0.02      # 2 cm collision checks, well under lambda_sf_obs - R
  near_radius: 0.8        # eq. 5 radius of the parent and rewire sets
  max_curvature: 8.0      # a 0.125 m turning radius: a way around from 0.32 m of an edge
  search_area: cover      # the search box holds a way around every obstacle it meets (paper: box)
  edge_cost: arc_length   # RRT* minimises the rollouts' length (paper: eq5)
  direct_first: on        # the direct control-law rollout to q_g is tried before sampling (paper: off)
  start_relaxation: on    # a robot inside a band is planned for out of it (paper: off)
  goal_extension_test: inflated  # q_g extended out of the lambda_sf_obs band (paper: obstacle)
  infeasibility_check: on        # walled-off goal regions fail at once, not after the whole budget (paper: off)
  warm_start: off                # each plan starts from q_r alone (on: from the path being followed, docs/parameters.md)
  fast_trig: off                 # libm's atan2/atan in the rollouts (on: fast_trig.hpp's, within 1-2 ulp; docs/parameters.md)
  goal_connect_radius: 0         # goal connection from every node (1.5: only within 1.5 m of q_g; docs/parameters.md)
  law_step: 0                    # the law at every rollout step (0.04: held over 4 cm, a MuJoCo timeout in 1000; docs/parameters.md)

pilot:
  speed: 1.0          # paper: v_u = 1 (Props. 2 and 3)
  kp: 2.0             # turns toward the goal in about 0.5 s
  kd: 0.1             # light damping of the heading error
  max_turn_rate: 3.0  # a person steering a stylus does not spin faster
  stop_distance: 0.25 # paper: the pilot stops 0.25 from the goal

sim:
  dt: 0.001             # 1 kHz physics and force loop (paper: 300-400 Hz)
  timeout: 60.0         # an episode of the protocol takes about 5 s
  replan_period: 0.1    # 10 Hz (paper: every 300-600 ms)
  replan: periodic      # every period (event: only when a trigger holds)
  replan_max_period: 0.5  # replan: event, plan at least every 0.5 s
  replan_goal_shift: 0.1  # replan: event, plan once q_g moved 0.1 m
  integrator: implicit    # MuJoCo plant (euler: faster, docs/physics.md)

stylus:               # the virtual Geomagic Touch (models/stylus.xml) and the pilot's hand; --operator stylus
  v_at_limit: 2.0     # full forward travel = 2 m/s: the pilot's 1 m/s sits mid-travel
  w_at_limit: 10.0    # full left travel = robot.w_max
  force_scale: 3.3    # the Touch's peak force for a full-travel command
  hand_stiffness: 2000.0  # a firm grip: 1.6 mm of yield at 3.3 N
  hand_damping: 19.0  # critically damped with the 45 g tip
  reaction_delay: 0.0 # eq. 9's instant response; a person's 0.1-0.3 s is an experiment (--set)
  force_gain: 1.0     # the hand goes along with the felt force exactly (Assumption 3)
  intent_noise_v: 0.0 # no noise in the intent (eq. 9's pilot)
  intent_noise_w: 0.0
  intent_noise_tau: 0.5  # a person's aim wanders over about half a second, when noise is on
  preset: none        # operator models as set below (--operator-preset expert|novice|distracted|adversarial: docs/operators.md)
  reaction: fixed     # one reaction_delay for every trial (ex_gaussian: drawn per trial and event)
  reaction_mu: 0.2    # ex_gaussian: a simple visual-manual response's body (s)
  reaction_sigma: 0.03
  reaction_tau: 0.08  # ... and its slow tail (s)
  intermittent_min: 0.0  # continuous control, eq. 9's hand (intermittent: 0.26-0.31 s)
  intermittent_max: 0.0
  motor_noise: 0.0    # no signal-dependent noise on the aim
  hand_stiffness_min: 0.0  # hand_stiffness and hand_damping every trial (drawn when max > 0)
  hand_stiffness_max: 0.0
  hand_damping_min: 0.0
  hand_damping_max: 0.0
  adversary_rate: 0.0      # no adversarial excursions
  adversary_duration: 1.0  # each excursion's length when on (s)

supervisor:           # the speed limit near obstacles, for people who react late (paper: off)
  mode: speed_limit
  stop_distance: 0.1  # defends 1 cm of clearance around R
  rate: 2.0           # within the Jetbot's 2.5 m/s^2 braking
  feedback: none      # the correction is not felt on the stylus (felt: K_F (u_exec - u_h) on top of f)
  feedback_gain: 0.5  # K_F with feedback: felt
  inside: retreat     # inside stop_distance the robot is driven away (hold: only stopped from closing)

metrics:              # constants of the per-trial metrics (docs/outputs.md)
  heading_tolerance: 0.2617993877991494  # intent latency: heading within 15 degrees of the goal's bearing
  continuous_force: 0.88  # the Geomagic Touch's continuous force (N)
  stylus_travel: 0.08     # full-travel stylus deflection (m), models/stylus.xml

latency:              # delays and rates of a lab (docs/latency.md); all 0: none (configs/lab.yaml sets them)
  plan_min: 0.0       # planning latency L, uniform in [plan_min, plan_max] (s)
  plan_max: 0.0
  force_rate: 0.0     # Algorithm 2's rate (Hz); 0: every physics step
  pose_delay: 0.0     # age of the pose the guidance sees (s)
  pose_rate: 0.0      # pose measurements per second; 0: every step
  pose_noise: 0.0     # position noise std dev (m)
  pose_noise_theta: 0.0  # heading noise std dev (rad)
  pose_dropout: 0.0   # share of pose measurements lost
  velocity_tau: 0.05  # velocity estimate's low-pass time constant (s), as conav-ros
  command_delay: 0.0  # age of the command the plant executes (s)
  command_rate: 0.0   # commands per second; 0: every step

protocol:             # the random scenes of conav run --seed and conav batch (--protocol paper|wide)
  arena_width: 5.0    # a 5 m x 5 m arena
  arena_height: 5.0
  obstacles: 5        # paper: 5 non-overlapping circles
  min_radius: 0.2     # radii ~ U[0.2, 0.5] m
  max_radius: 0.5
  min_start_goal: 3.0 # start and goal at least 3 m apart
  start_heading_spread: 0.7853981633974483  # start heading = bearing to the goal +- 45 deg
  goal_switch_probability: 0.0  # the person keeps one goal (paper); > 0: one goal switch per trial with it
  goal_switch_min_time: 1.0     # the switch's time ~ U[1, 3] s
  goal_switch_max_time: 3.0
  goal_switch_target: arena     # the new goal: a free point of the arena (arena) or back to the start (start)
  goal_switch_min_distance: 1.5 # arena: at least 1.5 m from the goal
  movers: 0           # obstacles that cross the start-goal line (paper: every obstacle stands still)
  mover_speed: 0.6    # their speed (m/s), walking
  mover_radius: 0.25  # their radius (m), a person's shoulders

assist:               # the literature's laws as conditions (docs/baselines.md); the paper's conditions ignore them
  cbf_alpha: 2.0      # cbf: hdot >= -alpha h (1/s)
  cbf_lookahead: 0.1  # cbf: h on the point 0.1 m ahead of the axle
  cbf_margin: 0.0     # cbf: no distance beyond R + lookahead
  cbf_k_f: 1.0        # cbf: F = K_F (u* - u_h)
  risk_t_lookahead: 2.0  # risk-field: Lam et al.'s t_la (s)
  risk_a_max: 1.0     # risk-field: braking deceleration (m/s^2), robot.a_max
  risk_d_min: 0.4     # risk-field: reach at a standstill (m), guidance.lambda_a
  risk_f_max: 1.5     # risk-field: force at risk 1, about eq. 6's peak
  blend_k: 1.0        # blend: F = K (u - u_h)
  blend_alpha_max: 1.0   # blend: alpha at full confidence
  blend_c_low: 0.0    # blend: no assistance for a command across P
  blend_c_high: 1.0   # blend: full assistance along P
  blend_lookahead: 0.5   # blend: u_robot steers toward P 0.5 m ahead

# The paper's method exactly ("Reactive and Safe Co-Navigation with Haptic
# Guidance", IROS 2023): every key at the paper's value where the paper states
# one, and where it is silent (the force mapping, the pilot's PD gains, the
# arena and radii of the random protocol, ...) the most literal reading, or
# conav's choice where there is none: a comment that names the paper gives
# its value, "paper: silent" or a reason marks the rest.
# configs/paper.yaml is this file with conav's departures switched on;
# docs/paper.md measures each of them.
#   conav batch --config configs/paper-exact.yaml --trials 100 --out out/exact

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
  c_min: 0.05              # paper: silent; conav's default, a dead band of about half R
  c_max: 0.30       # full f_o once the robot is clear of the path by twice its width
  c_act: 1.0        # paths more than a second of travel away are ignored
  detection_radius: 1.5   # covers q_g and f_c's reach (lead and braking included)
  angular_gain: 1.0        # paper: silent; the literal f_w = F.n (f = [f_v, f_w], no scale)
  path_irrelevance: 0.5   # five replans of travel
  fc_reference: nearest    # paper: eq. 6 on the nearest obstacle
  fc_lead_time: 0.0        # paper: no reaction allowance
  fc_merge_gap: 0.0        # paper: every obstacle on its own
  fc_combine: single       # paper: one obstacle, the nearest
  fc_point: centre         # paper: from the robot's centre
  fc_tangential: 0.0       # paper: f_c straight away from the obstacle
  path_comparison: total   # paper: Alg. 2 line 2, length(P_new) < length(P)
  new_path_offer: until_taken # paper: Alg. 2 line 1, the most recent path

planner:
  lambda_sf_obs: 0.20     # > v_max dt + R = 0.091 (Section III), with room for C_min
  epsilon: 1.0            # room to pass the protocol's largest obstacle beside the line
  psi: 1.5707963267948966 # +-90 deg: enough to swing around an obstacle, never reverse
  goal_extension_step: 0.1  # Delta: 0.1 m per step at unit speed
  max_t_ahead: 4.0        # stop extending past the detection radius
  iterations: 600         # deterministic schedule: a few ms per plan
  time_budget: 0.3         # paper: 300-600 ms per plan (real-time schedule)
  optimality_gap: 0.0      # paper: the whole budget
  refine_iterations: 0     # paper: the whole budget
  goal_bias: 0.1          # the usual RRT* goal bias
  goal_tolerance: 0.05    # a path ends within 5 cm of q_g
  goal_heading_tolerance: 1.5707963267948966  # q_g's heading is only a guess
  max_edge_length: 0.6    # steering rollouts up to 0.6 m
  rollout_step: 0.02      # 2 cm collision checks, well under lambda_sf_obs - R
  near_radius: 0.8        # eq. 5 radius of the parent and rewire sets
  max_curvature: 8.0      # a 0.125 m turning radius: a way around from 0.32 m of an edge
  search_area: box         # paper: Alg. 1 lines 6-7
  edge_cost: eq5           # paper: eq. 5 as distance and cost
  direct_first: off        # paper: Alg. 1 only samples
  start_relaxation: off    # paper: Remark 1 everywhere, near q_r too
  goal_extension_test: obstacle # paper: Alg. 1 line 2, q_g inside an obstacle
  infeasibility_check: off      # paper: every plan samples its whole budget
  warm_start: off               # paper: each plan starts from q_r alone
  fast_trig: off                # libm's inverse tangents (an implementation choice; the paper's planner has no such key)
  goal_connect_radius: 0        # paper: no radius (conav's goal connection from every node)
  law_step: 0                   # paper: the law at every step (an implementation choice; the paper has no such key)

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
  replan: periodic      # paper: a fixed period
  replan_max_period: 0.5  # replan: event only
  replan_goal_shift: 0.1  # replan: event only
  integrator: implicit    # MuJoCo plant (the paper's robot is real)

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
  mode: off                # paper: the person's command is never limited
  stop_distance: 0.1  # defends 1 cm of clearance around R
  rate: 2.0           # within the Jetbot's 2.5 m/s^2 braking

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

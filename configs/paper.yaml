# conav parameters for the paper's Section VI-A virtual-pilot experiments
# ("Reactive and Safe Co-Navigation with Haptic Guidance", IROS 2023).
# "paper:" marks the paper's own values; every other value is our choice,
# with its reason. Units: metres, seconds, radians. Check with:
#   conav validate --config configs/paper.yaml

control_law:
  k_phi: 6.0        # paper: k_phi = 6.0 (eq. 5)
  k_delta: 3.0      # paper: k_delta = 3.0 (eq. 5)
  beta: 0.4         # Park & Kuipers' public implementations: v = v_max / (1 + beta |kappa|^lambda)
  lambda: 2.0       # same source

robot:
  radius: 0.09      # Jetbot footprint fits a 0.09 m circle (design brief); paper requires lambda_o > R
  v_max: 1.0        # matches the pilot's unit speed (paper: ||q_u|| = 1); also the wheels' top speed (33 rad/s)
  a_max: 2.5        # the Jetbot's braking: its motors (0.08 N.m stall, models/jetbot_robot.xml) give ~2.6 m/s^2 (a
                    # test measures it); it tips over at ~3.9. t_ahead = v_max / a_max = 0.4 s: q_g is where the
                    # robot could stop. Braking from 1 m/s takes v^2 / 2a = 0.2 m of f_c's 0.29 m band (lambda_a
                    # minus Prop. 3's bound); at 1.0 it takes 0.5 m and the MuJoCo plant hits what the kinematic one
                    # (no inertia) stops short of. Seeds 0-99: MuJoCo 89 reached / 9 collided at 1.0, 98 / 2 at 2.5;
                    # kinematic 98 / 0 at 1.0 (2 timeouts: the pilot circles a goal beside it), 100 / 0 at 2.5.
                    # MuJoCo 100 / 0 at 2.5 once its wheels brake first and f_c measures from where the robot would
                    # stop (MujocoPlant, GuidanceController::setBrakingDeceleration; 999 / 0 of 1000)
  w_max: 10.0       # physical plants only: a Jetbot turns about 10 rad/s at full opposite wheel speed

guidance:
  k: 3.0            # paper: k = 3.0 (eq. 2); > v_u/(e^0.4 - 1) = 2.03 (eq. 16)
  lambda_a: 0.4     # paper: lambda_a = 0.4 (eq. 6)
  c_min: 0.1        # dead band: a pilot within 10 cm of the path feels nothing (about R)
  c_max: 0.30       # full f_o at 30 cm off the path, i.e. once the robot is clear of its own width twice
  c_act: 1.0        # paths more than 1 m away (a second of the pilot's travel) are ignored, as eq. 7 intends
  detection_radius: 1.5   # d: covers q_g (0.4 m ahead, more once extended) plus the largest obstacle radius of the protocol
  angular_gain: 12.0      # f_w = 12 F.n = F.n / l, l = 0.083 m (brief's default is 1): the point l ahead of the axle (inside R)
                          # then moves by q_u + f in the plane (v h + l w n = q_u + F), the holonomic v_r = v_u - k|f_c| of
                          # Prop. 3's proof (eq. 17), as long as w is not saturated; with a small gain f_v = F.h brakes an
                          # oblique approach only by cos(delta) while the pilot's PD turns back in. Seeds 0-99, kinematic:
                          # f_c alone collides 22 times at 5, 4 at 10, 0 at 20; proposed collides 4 times at 5, 0 at 12
                          # (with max_curvature 8 and a_max 1). Above ~12 the MuJoCo plant (|w| <= w_max, a_max on v)
                          # chatters: showcase_gap collided at 15 and 20
  path_irrelevance: 0.5   # Alg. 2 line 2: P whose end is > 0.5 m from q_g (five replans of travel at 1 m/s) is irrelevant
  fc_reference: stopping_point  # f_c from where the robot would stop (paper: nearest)
  fc_lead_time: 0.2       # ... if the person reacted 0.2 s late (paper: 0)
  fc_merge_gap: 0.4       # gaps the planner cannot use (2 lambda_sf_obs) are closed for f_c too (paper: 0, off)
  fc_combine: sum         # every obstacle pushes, clipped to eq. 6's largest magnitude (paper: single)
  fc_point: lookahead     # f_c measured 1/angular_gain ahead of the axle (paper: centre)
  fc_tangential: 0.1      # a stalled robot is turned aside (paper: 0)

planner:
  lambda_sf_obs: 0.20     # > v_max dt + R = 0.091 (Section III); 0.2 leaves C_min and the Prop. 3 margin
  epsilon: 1.0            # search box margin: room to pass the largest obstacle (0.5) + lambda_sf_obs + R beside the line
  psi: 1.5707963267948966 # heading window +-90 deg: enough to swing around an obstacle, never reverse
  goal_extension_step: 0.1  # Delta: extends q_g by 0.1 m per step at unit speed
  max_t_ahead: 4.0        # stop extending after 4 m of look-ahead: beyond the detection radius
  iterations: 600         # deterministic schedule: a few ms per plan on one core
  time_budget: 0.010      # real-time schedule: 10 ms per plan, 30-60x the paper's 300-600 ms
  optimality_gap: 0.02    # stop a plan once its path is within 2% of the straight line to q_g (no path to q_g is
                          # shorter): most replans are such near-straight paths, found by the first rollout; median
                          # plan 3.0 -> 0.4 ms in the showcase, 100 kinematic trials 16.4 -> 2.9-3.6 s (1.6 s with
                          # the skipped ticks of sim.replan_period). It changes which paths are taken: seeds 0-999,
                          # kinematic, 1000 / 0 / 0 (closest 0.112 m) at 0, 999 / 0 / 1 timeout (0.107 m) at 0.02
  goal_bias: 0.1          # usual RRT* goal bias
  goal_tolerance: 0.05    # a path ends within 5 cm of q_g
  goal_heading_tolerance: 1.5707963267948966  # within 90 deg of q_g's heading: a constant-velocity guess; an extended q_g behind an obstacle is reachable only from the side
  max_edge_length: 0.6    # steering rollouts up to 0.6 m
  rollout_step: 0.02      # 2 cm collision-check step, well under lambda_sf_obs - R = 0.11
  near_radius: 0.8        # eq. 5 neighbourhood for choose-parent and rewire
  search_area: cover      # the search box holds a way around every obstacle it meets (paper: box)
  max_curvature: 8.0      # 0.125 m turning radius: a robot heading straight at an obstacle still has a path around it
                          # from 0.32 m of the edge (0.38 m at 5), one replan (0.1 m at 1 m/s) later; seed 69 starts
                          # 0.41 m from an obstacle heading at it. The control law slows on such turns (v ~ 1/(1 + beta kappa^2))

pilot:
  speed: 1.0          # paper: v_u = ||q_u|| = 1 (Props. 2 and 3)
  kp: 2.0             # heading PD: turns toward the goal in ~0.5 s
  kd: 0.1             # light damping of the heading error
  max_turn_rate: 3.0  # a person steering a stylus does not spin faster than ~3 rad/s
  stop_distance: 0.25 # paper: the PD controller stops 0.25 from the goal

sim:
  dt: 0.001           # 1 kHz physics and force loop (the paper's loop ran at 300-400 Hz)
  timeout: 60.0       # an episode of the protocol takes ~5-10 s at unit speed
  replan_period: 0.1  # deterministic schedule: 10 Hz, 3-6x the paper's replanning rate (a tick whose path Algorithm 2
                      # would discard is skipped: the same episode, ~60 % fewer plans). At 0.2 s the 100-trial
                      # minimum falls from 0.120 / 0.116 m (kinematic / MuJoCo) to 0.095 / 0.106 m, under the
                      # Prop. 3 bound of 0.112

stylus:               # the virtual Geomagic Touch (models/stylus.xml) held by the pilot's hand; --operator stylus
  v_at_limit: 2.0     # full forward travel (80 mm) = 2 m/s: the pilot's 1 m/s sits mid-travel, so f_v shows both ways
  w_at_limit: 10.0    # full left travel = 10 rad/s = robot.w_max
  force_scale: 3.3    # a force worth a full-travel command renders 3.3 N, the Touch's peak (larger forces clip there)
  hand_stiffness: 2000.0  # a firm grip: 1.6 mm of yield at the Touch's 3.3 N, so the hand's own target dominates
  hand_damping: 19.0  # 2 sqrt(K m) with the 45 g tip: critically damped, settles in ~10 ms
  reaction_delay: 0.0 # 0 reproduces eq. 9; a person's 0.1-0.2 s is an experiment to run, not the default
  force_gain: 1.0     # the hand goes along with the felt force exactly (Assumption 3)
  intent_noise_v: 0.0 # no noise in the intent (eq. 9's pilot)
  intent_noise_w: 0.0
  intent_noise_tau: 0.5  # a person's aim wanders over about half a second, when noise is on

supervisor:           # the speed limit near obstacles, for operators who react late (paper: off)
  mode: speed_limit
  stop_distance: 0.1  # defends 1 cm of clearance (R = 0.09)
  rate: 2.0           # closing speed 2 m/s per metre of margin, within the MuJoCo Jetbot's 2.5 m/s^2 braking

protocol:             # the random scenes of conav run --seed and conav batch (--protocol paper|wide)
  arena_width: 5.0    # paper protocol: a 5 m x 5 m arena
  arena_height: 5.0
  obstacles: 5        # paper: 5 random non-overlapping circles
  min_radius: 0.2
  max_radius: 0.5
  min_start_goal: 3.0
  start_heading_spread: 0.7853981633974483

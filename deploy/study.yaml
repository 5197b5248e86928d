# The constants of conav's reproduction of the seed's simulation study (§IV-A).
# This file is exactly the built-in default (a test holds it so): `conav-sim study` without
# --config uses these values, and `--json` prints them under "params".
# Units are in the key names: m, m^2, s, m/s, rad/s, N per m/s. Ranges: see the code's
# validate() functions; a bad value is refused with a message naming it.

arena:                      # The random rooms: start and goal on opposite sides.
  x_min_m: 0
  y_min_m: 0
  x_max_m: 10
  y_max_m: 10
  static_obstacles: 9       # As in the seed.
  min_radius_m: 0.4
  max_radius_m: 0.8
  min_gap_m: 0.9            # Free space between obstacle boundaries: the robot fits between.
  side_band_m: 1.5          # Start within this of the left wall, goal of the right wall.

dynamic_obstacle:           # x_obs' = v_dyn sin(psi t), unknown to the planner.
  enabled: true
  radius_m: 0.4
  speed_mps: 0.5            # |v_dyn|, across the suggested path.
  psi_radps: 0.4            # Period 15.7 s; swing 2 |v_dyn| / psi = 2.5 m, centred on the path.
  min_path_fraction: 0.3    # Where along the suggested path it swings (drawn per trial).
  max_path_fraction: 0.7

sim:
  dt_s: 0.01                # Fixed step of eq. (10) and x' = u_ref; k_f dt must stay < 1.
  time_limit_s: 60
  robot_radius_m: 0.2       # About a LIMO; a collision is centre distance < r_obs + this.
  pilot_d_safe_m2: 1.2      # The disagreeing pilot's own buffer round what only it sees.
  unknown_radius_m: 0.5     # The obstacle only the disagreeing pilot sees (Fig. 6c's dogs).

planner:                    # Non-holonomic RRT* from the goal (see README).
  k_phi: 1.2                # Seed eq. (3)-(4).
  k_delta: 3.0
  speed_beta: 0.4
  speed_lambda: 2
  edge_step_m: 0.05
  edge_tolerance_m: 0.05
  edge_heading_tolerance_rad: 0.35
  max_turn_per_step_rad: 0.1
  max_curvature_1pm: 10
  max_length_factor: 2
  clearance_m: 0.45         # Covers the CBF's safe ring (0.41 m beyond a 0.4 m obstacle).
  max_extend_m: 1.0
  rewire_gamma: 12
  max_rewire_radius: 2.5
  nearest_candidates: 10
  max_nodes: 2000           # A new tree per trial, as in the seed.
  max_time_s: 30
  start_bias: 0.05
  seed: 1                   # Ignored by studies: each trial's planner seed comes from its own.

guidance:                   # Algorithm 1 and eq. (5)-(11); the seed leaves these unstated.
  k_f: 10                   # Force gain of eq. (9); with eq. (10) u_ref tracks in 0.1 s.
  p: 1.6                    # CLF rate: |u_clf| = 0.8 (1/s) x distance to the temp goal.
  q: 4                      # alpha(h) = q h.
  d_safe_m2: 0.5            # Eq. (7): h >= 0 keeps sqrt(r^2 + 0.5) between centres.
  robot_radius_m: 0         # The seed's point robot; > 0 counts the robot's radius with every obstacle's.
  max_speed_mps: 1.0        # U: the speed limit of the CLF and the CBF-QP.
  speed_polygon_sides: 16
  use_obstacle_velocity: false  # The seed's form; true adds the obstacles' velocities.
  lookahead_points: 20      # c: 1 m ahead along the path.
  d_max_m: 0.6              # Farther from the path than this and a new path is sought.
  goal_tolerance_m: 0.15    # epsilon.
  zero_command_mps: 1e-6    # Algorithm 1 line 8: no force at u_ref = 0.
  k_v: 1                    # Haptic split gains (seed §IV-B).
  k_omega: 1
  turn_toward_safe_velocity: false  # The seed's F_omega; true turns toward u_cbf instead.
  max_force_n: 25                # Replies carry at most this force (N); the study never bounds it.
  cbf_lookahead_m: 0.1      # l: the look-ahead CBF's point, ahead of the axle (--cbf-model lookahead).
  max_yaw_rate_radps: 2     # The look-ahead CBF's turn-rate limit (keep it the robot's).
  braking_decel_mps2: 0.5  # Look-ahead CBF only: the braking margin (0: none).
  shield: false             # The safety shield (--shield): the CBF filters the pilot's command.
  shield_braking_decel_mps2: 0.15  # The look-ahead shield's margin; it counts obstacle velocities.
  shield_accel_mps2: 1.0    # The base's accelerations, as the shield's way-out check assumes.
  shield_yaw_accel_radps2: 4
  grid_range_m: 2.0         # Grid maps: the CBF sees the blocking cells this near the robot,
  grid_max_constraints: 16  # at most this many (the nearest in as many sectors around it).

robot:                      # The unicycle of --robot unicycle (the point robot has no limits).
  max_speed_mps: 1.0        # An AgileX LIMO's top speed.
  max_yaw_rate_radps: 2     # The stylus mapping's limit.
  max_accel_mps2: 1.0       # Ours: the LIMO's data sheet gives none.
  max_yaw_accel_radps2: 4

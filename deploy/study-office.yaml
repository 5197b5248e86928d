# The study in a building (`conav-sim study --map deploy/maps/office.yaml --config
# deploy/study-office.yaml`): deploy/study.yaml's constants, but for 0.9 m doors. The seed's
# barrier h = |x - o|^2 - r^2 - d_safe keeps sqrt(r^2 + d_safe) from an obstacle's centre: with
# its d_safe of 0.5 that is 0.71 m from every wall cell (no door passes), and no single d_safe
# both passes a door and keeps a 0.2 m robot off a 0.4 m person. So here the robot's radius
# is counted with every obstacle's (robot_radius_m), d_safe is a small margin beyond contact,
# the barriers count the obstacles' velocities, and the planner keeps 0.3 m from the walls.
# docs/maps.md, "The study in buildings", derives the numbers.

arena:                      # Unused with --map (the building is the room).
  x_min_m: 0
  y_min_m: 0
  x_max_m: 10
  y_max_m: 10
  static_obstacles: 9
  min_radius_m: 0.4
  max_radius_m: 0.8
  min_gap_m: 0.9
  side_band_m: 1.5

dynamic_obstacle:           # The study's rules, as deploy/study.yaml.
  enabled: true
  radius_m: 0.4
  speed_mps: 0.5
  psi_radps: 0.4
  min_path_fraction: 0.3
  max_path_fraction: 0.7

sim:
  dt_s: 0.01
  time_limit_s: 120         # Trips of up to 38 m through rooms and a corridor.
  robot_radius_m: 0.2
  pilot_d_safe_m2: 1.2
  unknown_radius_m: 0.5

planner:
  k_phi: 1.2
  k_delta: 3.0
  speed_beta: 0.4
  speed_lambda: 2
  edge_step_m: 0.05
  edge_tolerance_m: 0.05
  edge_heading_tolerance_rad: 0.35
  max_turn_per_step_rad: 0.1
  max_curvature_1pm: 10
  max_length_factor: 2
  clearance_m: 0.3          # From the walls: a 0.9 m door leaves the centre a band of 0.3 m.
  max_extend_m: 1.0
  rewire_gamma: 12
  max_rewire_radius: 2.5
  nearest_candidates: 10
  max_nodes: 5000           # A 38 m trip needs more of the tree than the 10 m arena.
  max_time_s: 1.5           # A draw whose tree has not reached its start by then is drawn again.
  start_bias: 0.05
  seed: 1

guidance:
  k_f: 10
  p: 1.6
  q: 4
  d_safe_m2: 0.05           # Beyond contact: sqrt(0.6^2 + 0.05) = 0.64 m from a person's centre.
  robot_radius_m: 0.2       # The robot's, counted with every obstacle's radius.
  max_speed_mps: 1.0
  speed_polygon_sides: 16
  use_obstacle_velocity: true  # A person walking at the robot: the barrier counts it.
  lookahead_points: 20
  d_max_m: 0.6
  goal_tolerance_m: 0.15
  zero_command_mps: 1e-6
  k_v: 1
  k_omega: 1
  turn_toward_safe_velocity: false
  max_force_n: 25
  cbf_lookahead_m: 0.1
  max_yaw_rate_radps: 2
  braking_decel_mps2: 0.5
  shield: false
  shield_braking_decel_mps2: 0.15
  shield_accel_mps2: 1.0
  shield_yaw_accel_radps2: 4
  grid_range_m: 2.0
  grid_max_constraints: 16

robot:
  max_speed_mps: 1.0
  max_yaw_rate_radps: 2
  max_accel_mps2: 1.0
  max_yaw_accel_radps2: 4

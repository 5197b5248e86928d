# conav-server's settings for sessions in a building (a SLAM map with 0.9 m doors, such as
# deploy/maps/office.yaml): `conav-server --config deploy/server-building.yaml`. Keys left out
# keep deploy/server.yaml's defaults. deploy/server.yaml's d_safe_m2 of 0.5 keeps a robot's
# centre sqrt(0.5) = 0.71 m from every wall cell, and its planner clearance of 0.45 m leaves no
# band through a 0.9 m door, so here, as deploy/study-office.yaml (docs/maps.md, "The study in
# buildings"): the robot's radius is counted with every obstacle's, d_safe is a small margin
# beyond contact, the barriers count obstacle velocities, and the planner keeps 0.3 m from walls.
listen: 127.0.0.1:50051
metrics_listen: ""

planner:
  clearance_m: 0.3          # A 0.9 m door leaves the centre a band of 0.3 m.
  max_nodes: 5000           # Trips through rooms and a corridor need more of the tree.

guidance:
  d_safe_m2: 0.05           # Beyond contact: sqrt(0.6^2 + 0.05) = 0.64 m from a person's centre.
  robot_radius_m: 0.2       # The robot's (a LIMO's), counted with every obstacle's radius.
  use_obstacle_velocity: true

# An example map file for `conav-sim plan --map deploy/maps/corridor.yaml`.
# Units: metres and radians, in the map frame (x right, y up, theta counter-clockwise from +x).
name: corridor
bounds: [0, 0, 12, 4]          # x_min, y_min, x_max, y_max
obstacles:                     # circles: centre x, y and radius r
  - {x: 3.0, y: 1.2, r: 0.5}
  - {x: 4.5, y: 2.9, r: 0.6}
  - {x: 6.5, y: 1.4, r: 0.7}
  - {x: 8.5, y: 2.7, r: 0.5}
  - {x: 10.0, y: 1.2, r: 0.4}
start: [0.8, 2.0, 0.0]         # x(t0): x, y, theta
goal: [11.2, 2.0, 0.0]         # x_f

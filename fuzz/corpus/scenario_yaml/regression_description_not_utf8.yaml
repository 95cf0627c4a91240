# Paper case 3: UAV(b) heads -pi/2 (velocity (0, -51.5, 5); the printed heading is wrong) and turns right.
name: case3
description: "Paper case 6: head-”n intruder on a turn"
duration_s: 100
dt_s: 0.01
t_sam_s: 1
avoidance:
  r_safe_m: 556
  c_r: 0.01
  mode: auto
ownship:
  id: a
  position_m: [-983.1, 0, 50]
  velocity_mps: [0, 51.5, 5]
  heading_rate_rad_s: -0.0523
intruders:
  - id: b
    position_m: [983.1, 1966.2, 50]
    velocity_mps: [0, -51.5, 5]
    heading_rate_rad_s: -0.0523

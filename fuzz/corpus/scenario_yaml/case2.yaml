# Paper case 2: both UAVs turn right at -0.0523 rad/s; UAV(b) crosses from the left. No acceleration.
name: case2
description: "Paper case 2: crossing intruder on a turn"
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
    position_m: [-983.1, 1966.2, 50]
    velocity_mps: [51.5, 0, 5]
    heading_rate_rad_s: -0.0523

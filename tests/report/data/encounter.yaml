name: report_encounter
description: head-on encounter in a right turn, like paper case 1 (test fixture of the report)
duration_s: 100
avoidance:
  r_safe_m: 556
  c_r: 0.01
ownship:
  id: a
  position_m: [-983, 0, 1000]
  velocity_mps: [0, 51.41, 0]
  heading_rate_rad_s: -0.0523
intruders:
  - id: b
    position_m: [1545, 983, 1000]
    velocity_mps: [-51.5, 0, 0]
    acceleration_mps2: [0, 1, 0.5]

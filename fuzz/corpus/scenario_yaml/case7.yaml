# Paper case 7 (the comparison with FFTC and DAPF): case 1 with both UAVs level and c_r = 0.
name: case7
description: "Paper case 7: case 1 level, c_r = 0"
duration_s: 100
dt_s: 0.01
t_sam_s: 1
avoidance:
  r_safe_m: 556
  c_r: 0
  mode: auto
ownship:
  id: a
  position_m: [-983.1, 0, 50]
  velocity_mps: [0, 51.5, 0]
  heading_rate_rad_s: -0.0523
intruders:
  - id: b
    position_m: [0, 3165.6, 50]
    velocity_mps: [0, -51.5, 0]
    acceleration_mps2: [0, -2, 0]
    acceleration_period_s: 120

# Paper case 1 (section VIII, Table 5), corrected as docs/design.md section 5.7 says: UAV(a) turns right at
# -0.0523 rad/s (a 983 m radius about the origin); UAV(b) flies straight at it with the unknown
# acceleration (0, -2, 0) m/s^2 times cos(pi t / 60).
name: case1
description: "Paper case 1: one intruder with unknown acceleration, heading avoidance"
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
    position_m: [0, 3165.6, 50]
    velocity_mps: [0, -51.5, 5]
    acceleration_mps2: [0, -2, 0]
    acceleration_period_s: 120

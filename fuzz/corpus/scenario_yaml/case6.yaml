# Paper case 6: a 600-s run; UAV(a) flies level (the printed v_z is wrong) and turns right at -0.0238 rad/s;
# the intruders of case 4; combined avoidance forced.
name: case6
description: "Paper case 6: three intruders, combined mode, 600 s"
duration_s: 600
dt_s: 0.01
t_sam_s: 1
avoidance:
  r_safe_m: 450
  c_r: 0.04
  mode: combined
ownship:
  id: a
  position_m: [-2162.1, 0, 100]
  velocity_mps: [0, 51.5, 0]
  heading_rate_rad_s: -0.0238
intruders:
  - id: b1
    position_m: [0, -1735.3, 90]
    velocity_mps: [0, 51.5, 0.5]
    acceleration_mps2: [0, 2, 0]
    acceleration_period_s: 120
  - id: b2
    position_m: [779.4, -2185.3, 90]
    velocity_mps: [0, 51.5, 0.5]
    acceleration_mps2: [0, 2, 0]
    acceleration_period_s: 120
  - id: b3
    position_m: [-779.4, -2185.3, 90]
    velocity_mps: [0, 51.5, 0.5]
    acceleration_mps2: [0, 2, 0]
    acceleration_period_s: 120

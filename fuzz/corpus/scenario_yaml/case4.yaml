# Paper case 4: three intruders in a vee with unknown acceleration (0, 2, 0) m/s^2 times cos(pi t / 60);
# heading avoidance forced, as in the paper.
name: case4
description: "Paper case 4: three intruders, horizontal mode"
duration_s: 100
dt_s: 0.01
t_sam_s: 1
avoidance:
  r_safe_m: 450
  c_r: 0.01
  mode: horizontal
ownship:
  id: a
  position_m: [50, 1544.3, 100]
  velocity_mps: [0, -51.5, 0]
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

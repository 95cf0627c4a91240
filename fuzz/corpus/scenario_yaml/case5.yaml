# Paper case 5: the intruders of case 4 crossing from the side; elevation avoidance forced.
name: case5
description: "Paper case 5: three intruders, vertical mode"
duration_s: 100
dt_s: 0.01
t_sam_s: 1
avoidance:
  r_safe_m: 450
  c_r: 0.01
  mode: vertical
ownship:
  id: a
  position_m: [2165.1, 0, 90]
  velocity_mps: [-51.5, 0, 0]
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

# The default encounter model (docs/encounters.md). Every key is optional; a range is a number or [lo, hi],
# drawn uniformly. Angles in degrees (keys end in _deg), everything else SI.
name: default
description: "1-3 intruders, each a real conflict (miss < r_safe) with the ownship's plan, five kinds of unknown motion"
duration_s: 100
t_sam_s: 1
r_safe_m: [300, 600]
c_r: [0.0, 0.05]
r_collision_fraction: 0.1        # near collision: d_min < 0.1 r_safe
ownship:
  speed_mps: [40, 60]
  turn_probability: 0.5          # the plan is a helix with this probability, else a line
  turn_rate_deg_s: [1, 3]        # magnitude; the side is a fair coin
  climb_probability: 0.3
  climb_deg: [-5, 5]
intruders:
  count_weights: [0.6, 0.3, 0.1] # P(1), P(2), P(3) intruders
  t_ca_s: [30, 70]               # time of the built closest approach
  horizontal_miss_fraction: [0, 0.9]   # |horizontal miss| / r_safe, side a fair coin
  vertical_miss_fraction: [-0.3, 0.3]  # vertical miss / r_safe
  miss_max_fraction: 0.95        # |miss vector| < 0.95 r_safe (redrawn otherwise)
  speed_mps: [30, 80]
  encounter_angle_deg: [-180, 180]     # intruder heading minus ownship heading at t_ca
  climb_deg: [-10, 10]
  min_initial_range_factor: 1.5  # each intruder starts beyond 1.5 A_t
  speed_limits_mps: [20, 150]    # accelerating intruders stay inside over the run (redrawn otherwise)
motion:
  weights: {none: 0.2, constant_acceleration: 0.2, paper: 0.2, constant_turn: 0.2, random_jerk: 0.2}
  constant_acceleration: {along_mps2: [-0.4, 0.4]}
  paper: {amplitude_mps2: [0.5, 2.5], vertical_fraction: 0.25, period_s: 120}   # a0 cos(2 pi t / 120)
  constant_turn: {turn_rate_deg_s: [1, 6]}
  random_jerk: {knot_interval_s: 10, acceleration_max_mps2: 2.0, vertical_fraction: 0.25}

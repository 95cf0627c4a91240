# A harsher encounter model than default.yaml (docs/encounters.md, docs/safety.md): intruders accelerate up to
# 3 m/s^2 and turn up to 8 deg/s, the alert buffer c_r goes down to 0, and intruders start closer. Every key is
# optional; a range is a number or [lo, hi], drawn uniformly. Angles in degrees (keys end in _deg), everything else SI.
name: harsh
description: "1-3 intruders, each a real conflict, accelerations up to 3 m/s^2, turns up to 8 deg/s, c_r from 0"
duration_s: 100
t_sam_s: 1
r_safe_m: [300, 600]
c_r: [0.0, 0.03]
r_collision_fraction: 0.1
ownship:
  speed_mps: [40, 60]
  turn_probability: 0.5
  turn_rate_deg_s: [1, 3]
  climb_probability: 0.3
  climb_deg: [-5, 5]
intruders:
  count_weights: [0.5, 0.3, 0.2]
  t_ca_s: [25, 70]
  horizontal_miss_fraction: [0, 0.9]
  vertical_miss_fraction: [-0.3, 0.3]
  miss_max_fraction: 0.95
  speed_mps: [30, 90]
  encounter_angle_deg: [-180, 180]
  climb_deg: [-10, 10]
  min_initial_range_factor: 1.5
  speed_limits_mps: [20, 150]
motion:
  weights: {none: 0.1, constant_acceleration: 0.2, paper: 0.2, constant_turn: 0.3, random_jerk: 0.2}
  constant_acceleration: {along_mps2: [-1.0, 1.0]}
  paper: {amplitude_mps2: [1.0, 3.0], vertical_fraction: 0.25, period_s: 60}
  constant_turn: {turn_rate_deg_s: [2, 8]}
  random_jerk: {knot_interval_s: 8, acceleration_max_mps2: 3.0, vertical_fraction: 0.25}

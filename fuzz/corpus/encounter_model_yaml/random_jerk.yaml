name: jerk
duration_s: 60
t_sam_s: 0.5
r_safe_m: [100, 900]
c_r: 0.02
intruders:
  count_weights: [0, 0, 1]
  t_ca_s: [20, 50]
motion:
  weights: {none: 0, constant_acceleration: 0, paper: 0, constant_turn: 0, random_jerk: 1}
  random_jerk: {knot_interval_s: 2, acceleration_max_mps2: 4, vertical_fraction: 0.5}

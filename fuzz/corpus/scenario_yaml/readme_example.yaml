name: case1                      # identifier, used for the default output directory out/<name>
description: "free text"
duration_s: 100
dt_s: 0.01                       # RK4 step; must divide t_sam_s
t_sam_s: 1                       # decision period
seed: 0
strategy: es                     # default strategy of `run`
avoidance:
  r_safe_m: 556                  # safety radius
  c_r: 0.01                      # alert threshold A_t = r_safe (1 + c_r)
  mode: auto                     # auto | horizontal | vertical | combined
  after_avoidance: hold          # hold | resume_plan
  protect_approaching: false     # also keep approaching, not yet conflicting intruders outside A_t
  tangency_tolerance_m: 1.0e-6   # in conflict when the miss falls short of A_t by at least this; 0 = the paper
  track_lookahead_s: 10          # plan tracking in nominal flight; 0 = the paper's open loop
limits:                          # the fixed-wing model (defaults shown)
  turn_rate_max_deg_s: 10
  elevation_rate_max_deg_s: 15
  bank_max_deg: 45
  climb_max_deg: 30
  dive_max_deg: 30
  speed_min_mps: 40
  speed_max_mps: 110
  acceleration_max_mps2: 5
  t_phi_s: 0                     # first-order bank response; 0 = ideal
  t_theta_s: 0
ownship:
  id: a
  position_m: [-983.1, 0, 50]    # x east, y north, z up (docs/conventions.md)
  velocity_mps: [0, 51.5, 5]
  heading_rate_rad_s: -0.0523    # the planned path: a helix (or a line with 0)
intruders:
  - id: b
    position_m: [0, 3165.6, 50]
    velocity_mps: [0, -51.5, 5]
    heading_rate_rad_s: 0          # constant turn rate
    acceleration_mps2: [0, -2, 0]  # unknown to the ownship: this vector times cos(2 pi t / period)
    acceleration_period_s: 120
    # or, instead of the cosine, a piecewise-linear acceleration profile (used by `sweep`/`replay`):
    # acceleration_knots_mps2: [[0, -2, 0], [0, 1, 0]]   # knots, linear in between (constant jerk)
    # acceleration_knot_interval_s: 20
strategy_params:                   # per-strategy overrides, SI units, validated by the strategy
  orca: {time_horizon_s: 60}

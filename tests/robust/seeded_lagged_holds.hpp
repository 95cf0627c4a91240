// The seeded lagged holds of the ownship predictor's tests (test_prediction.cpp, test_lagged_steady.cpp): bank and
// elevation lags, three sample times and strides, speeds over the envelope, banks, winds, turns large, small, at the
// rate limit's edge, near zero and none, elevation and speed changes.
#pragma once

#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/robust/prediction.hpp>

#include <cstddef>
#include <random>

namespace deconflict::robust::test_holds {

struct LaggedCase {
  double t_phi, t_theta, t_sam;
  std::size_t stride;
};
inline constexpr LaggedCase kLaggedCases[] = {{0.5, 0.0, 1.0, 1}, {0.2, 0.0, 1.0, 1}, {1.5, 0.0, 1.0, 1}, {0.5, 0.4, 1.0, 1},
                                              {0.0, 0.4, 1.0, 1}, {0.5, 0.0, 0.5, 2}, {1.0, 0.3, 0.25, 4}};

inline model::FixedWingLimits laggedLimits(const LaggedCase& c) {
  model::FixedWingLimits limits;
  limits.t_phi_s = c.t_phi;
  limits.t_theta_s = c.t_theta;
  return limits;
}

struct SeededHold {
  OwnshipKinematics start;
  HoldCommand command;
  Vec3 wind;  // up to 15 m/s per axis every other trial, else none
};

// The trial-th hold of a case, drawn from rng: a start within 1 km, banked up to 40 degrees (level every fifth
// trial), climbing or diving up to 5 degrees; the turn by trial % 6 (large, 2 degrees, 1e-6 rad, none, the rate
// limit's turn over a sample within 1e-9, 30 degrees); a new elevation every third trial, a new speed every fourth.
inline SeededHold seededHold(std::mt19937_64& rng, const model::FixedWingLimits& limits, double t_sam_s, int trial) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 v0 = velocityFrom(limits.speed_min_mps + (limits.speed_max_mps - limits.speed_min_mps) * 0.5 * (u(rng) + 1.0),
                               kPi * u(rng), degToRad(5.0) * u(rng));
  const double bank0 = trial % 5 == 0 ? 0.0 : degToRad(40.0) * u(rng);
  double turn = 0.0;
  switch (trial % 6) {
    case 0: turn = kPi * u(rng); break;
    case 1: turn = degToRad(2.0) * u(rng); break;
    case 2: turn = 1e-6 * u(rng); break;
    case 3: turn = 0.0; break;
    case 4: turn = limits.turn_rate_max_rad_s * t_sam_s * (1.0 + 1e-9 * u(rng)); break;  // at the limit's edge
    default: turn = degToRad(30.0) * u(rng); break;
  }
  const bool level = trial % 3 != 0;
  const HoldCommand c{headingOf(v0) + turn, level ? elevationOf(v0) : degToRad(20.0) * u(rng),
                      trial % 4 == 0 ? v0.norm() + 15.0 * u(rng) : v0.norm()};
  const OwnshipKinematics s = kinematicsOf(Vec3(1000.0 * u(rng), 1000.0 * u(rng), 50.0 * u(rng)), v0, bank0);
  const Vec3 wind = trial % 2 == 0 ? Vec3(15.0 * u(rng), 15.0 * u(rng), 0.0) : Vec3(Vec3::Zero());
  return {s, c, wind};
}

}  // namespace deconflict::robust::test_holds

// FFTC (reconstructed): the sampled disturbance observer converges to a constant disturbance, and the law holds
// the miss distance near the cone radius R in a head-on encounter with a sinusoidal intruder acceleration.
#include "test_support.hpp"

#include <deconflict/sim/simulate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace deconflict::strategies {
namespace {

TEST(FftcObserver, ConvergesToAConstantDisturbance) {
  FftcObserver o;
  for (int k = 0; k < 10; ++k) o.update(2.0, 5.0, 1.0);
  EXPECT_NEAR(o.d_hat_mps2, 2.0, 1e-12);
  // A slow observer (l t_sam = 0.5) converges too, geometrically with ratio exp(-0.5).
  FftcObserver slow;
  for (int k = 0; k < 60; ++k) slow.update(-1.5, 0.5, 1.0);
  EXPECT_NEAR(slow.d_hat_mps2, -1.5, 1e-10);
}

TEST(FftcObserver, EstimatesTheIntrudersLateralAcceleration) {
  // Head-on along x, the intruder accelerating at a constant 1.5 m/s^2 sideways (+y). Its acceleration normal to
  // the LOS (the disturbance d) is 1.5 m/s^2 to within the small LOS tilt: the observer fed with what FFTC measures
  // every sample converges to it.
  const double a = 1.5;
  FftcObserver o;
  Vec3 previous(-50.0, 0.0, 0.0);
  for (int k = 1; k <= 12; ++k) {
    const double t = k;
    const Vec3 own_p(50.0 * t, 0, 0), own_v(50, 0, 0);
    const Vec3 b_p(8000.0 - 50.0 * t, 200.0 + 0.5 * a * t * t, 0.0), b_v(-50.0, a * t, 0.0);
    o.update(fftcMeasuredDisturbance(b_p - own_p, b_v - own_v, own_v, previous, b_v, 1.0), 5.0, 1.0);
    previous = b_v;
  }
  EXPECT_NEAR(o.d_hat_mps2, a, 0.02 * a);
}

sim::Scenario headOn() {
  sim::Scenario s;
  s.name = "fftc_head_on";
  s.duration_s = 80.0;
  s.guidance.avoidance.r_safe_m = 556.0;
  s.guidance.avoidance.c_r = 0.01;
  s.ownship.position_m = Vec3(0, 0, 50);
  s.ownship.velocity_mps = Vec3(0, 51.5, 0);
  sim::IntruderSpec b;
  b.id = "b";
  b.motion.position_m = Vec3(0, 3165.6, 50);
  b.motion.velocity_mps = Vec3(0, -51.5, 0);
  b.motion.acceleration_mps2 = Vec3(1.0, -2.0, 0.0);  // the paper's 2 cos(pi t / 60) along the track, and sideways
  b.motion.acceleration_period_s = 120.0;
  s.intruders.push_back(b);
  return s;
}

TEST(FftcStrategy, HoldsTheMissNearRHeadOnWithSinusoidalIntruderAcceleration) {
  const sim::Scenario s = headOn();
  StrategyContext c;
  c.plan = s.ownship.plan();
  c.guidance = s.guidance;
  c.limits = s.limits;
  c.max_intruders = 1;
  FftcStrategy f(c);
  const sim::RunResult r = sim::simulate(s, f);
  const double R = s.guidance.avoidance.alertThreshold();
  // Near R: within 3 % (the law rides the cone boundary; the turn-rate limit and the 1 s sampling let it lag).
  EXPECT_NEAR(r.metrics.d_min_m, R, 0.03 * R);
  EXPECT_TRUE(r.metrics.commands_within_limits);
  // Without avoidance the two would pass within a few tens of metres.
  PlanFollower none(c);
  EXPECT_LT(sim::simulate(s, none).metrics.d_min_m, 0.5 * R);
}

}  // namespace
}  // namespace deconflict::strategies

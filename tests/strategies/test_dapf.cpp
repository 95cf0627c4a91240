// DAPF (reconstructed): the repulsion points away from the intruder, the heading rate stays within w_max and the
// speed within the model's limits, over seeded random states.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace deconflict::strategies {
namespace {

TEST(DapfRepulsion, PointsAwayFromApproachingIntrudersAndVanishesOtherwise) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(-3000.0, 3000.0), vel(-110.0, 110.0);
  const DapfParams p;
  int approaching = 0;
  for (int k = 0; k < 10000; ++k) {
    const Vec3 own_v(vel(rng), vel(rng), 0.2 * vel(rng));
    const core::IntruderState b{Vec3(pos(rng), pos(rng), 0.2 * pos(rng)), Vec3(vel(rng), vel(rng), 0.2 * vel(rng))};
    const Vec3 f = dapfRepulsion(p, 556.0, 5.0, Vec3::Zero(), own_v, b);
    ASSERT_TRUE(f.allFinite());
    const Vec3 n_ro = b.position_m.normalized();
    const double v_ro = (own_v - b.velocity_mps).dot(n_ro);
    if (v_ro > 0.0 && b.position_m.norm() - 556.0 < p.rho_0_m) {
      ++approaching;
      EXPECT_LT(f.dot(n_ro), 0.0) << "k=" << k;  // away from the intruder
    } else {
      EXPECT_EQ(f.squaredNorm(), 0.0) << "k=" << k;
    }
  }
  EXPECT_GT(approaching, 1000);
}

TEST(DapfStrategy, HeadingRateWithinWmaxAndSpeedWithinLimits) {
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> pos(-2500.0, 2500.0), vel(-100.0, 100.0), speed(40.0, 110.0),
      angle(-3.14159, 3.14159);
  const StrategyContext c = testing::context(Vec3::Zero(), Vec3(51.5, 0, 0), 2);
  DapfStrategy d(c);
  int active = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec3 own_p(pos(rng), pos(rng), 50.0);
    const Vec3 own_v = velocityFrom(speed(rng), angle(rng), 0.0);
    const std::vector<core::IntruderState> b{{own_p + Vec3(pos(rng), pos(rng), 0.0), Vec3(vel(rng), vel(rng), 0.0)},
                                             {own_p + Vec3(pos(rng), pos(rng), 0.0), Vec3(vel(rng), vel(rng), 0.0)}};
    const core::StrategyOutput out = d.decide(testing::input(k, own_p, own_v, b));
    ASSERT_TRUE(testing::finite(out));
    EXPECT_GE(out.speed_mps, c.limits.speed_min_mps);
    EXPECT_LE(out.speed_mps, c.limits.speed_max_mps);
    if (out.phase == core::Phase::kAvoiding) {
      ++active;
      EXPECT_LE(std::abs(wrapAngle(out.heading_rad - headingOf(own_v))), d.params().w_max_rad_s * 1.0 + 1e-12);
    }
  }
  EXPECT_GT(active, 500);
}

}  // namespace
}  // namespace deconflict::strategies

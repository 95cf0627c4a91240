// The Table 4 state machine: nominal -> avoiding -> holding -> recovering -> nominal.
#include <deconflict/core/guidance.hpp>

#include "kinematic_ownship.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace deconflict::core {
namespace {

GuidanceParams paperParams() {
  GuidanceParams p;
  p.avoidance.r_safe_m = 556;
  p.avoidance.c_r = 0.01;
  return p;
}

using test::Kinematic;

TEST(Guidance, NominalAimsAtThePlanOneSampleAhead) {
  const PlannedPath plan({0, 0, 0}, {0, 50, 0}, -0.05);
  Guidance g(paperParams(), plan, 0);
  const GuidanceOutput out = g.update(3.0, {plan.at(3.0).position_m, plan.at(3.0).velocity_mps}, {});
  EXPECT_EQ(out.phase, Phase::kNominal);
  EXPECT_NEAR(out.heading_rad, plan.at(4.0).heading_rad, 1e-12);
  EXPECT_FALSE(out.conflict);
}

TEST(Guidance, TooManyIntrudersThrow) {
  Guidance g(paperParams(), PlannedPath({0, 0, 0}, {50, 0, 0}, 0), 1);
  std::vector<IntruderState> two(2, IntruderState{{5000, 0, 0}, {-50, 0, 0}});
  EXPECT_THROW(g.update(0, {{0, 0, 0}, {50, 0, 0}}, two), PreconditionError);
  EXPECT_THROW(g.update(NAN, {{0, 0, 0}, {50, 0, 0}}, std::span(two.data(), 1)), PreconditionError);
}

TEST(Guidance, BadParamsThrowAtConstruction) {
  GuidanceParams p = paperParams();
  p.t_sam_s = 0;
  EXPECT_THROW(Guidance(p, PlannedPath({0, 0, 0}, {50, 0, 0}, 0), 1), PreconditionError);
}

// Head-on on a straight plan: the whole cycle, and the UAV ends back on its (re-timed) plan.
TEST(Guidance, HeadOnEpisodeRunsEveryPhaseAndReturnsToPlan) {
  const PlannedPath plan({0, 0, 0}, {50, 0, 0}, 0.0);
  GuidanceParams params = paperParams();
  Guidance g(params, plan, 1);
  Kinematic own{{0, 0, 0}, 50, 0, 0};
  std::vector<Phase> phases;
  std::vector<RecoveryStage> stages;
  double d_min = 1e9;
  for (int k = 0; k <= 200; ++k) {
    const double t = k;
    const IntruderState b{{6000 - 50.0 * t, 30, 0}, {-50, 0, 0}};
    d_min = std::min(d_min, (b.position_m - own.p).norm());
    // The intruder is seen from t = 10 s on (ES alerts at any range once the miss is below A_t).
    const std::span<const IntruderState> seen = k < 10 ? std::span<const IntruderState>() : std::span(&b, 1);
    const GuidanceOutput out = g.update(t, own.state(), seen);
    if (phases.empty() || phases.back() != out.phase) phases.push_back(out.phase);
    if (out.phase == Phase::kRecovering && (stages.empty() || stages.back() != out.stage)) stages.push_back(out.stage);
    own.fly(out, 1.0);
  }
  ASSERT_GE(phases.size(), 4u);
  EXPECT_EQ(phases[0], Phase::kNominal);
  EXPECT_EQ(phases[1], Phase::kAvoiding);
  EXPECT_EQ(phases.back(), Phase::kNominal);
  EXPECT_NE(std::find(phases.begin(), phases.end(), Phase::kRecovering), phases.end());
  EXPECT_NE(std::find(stages.begin(), stages.end(), RecoveryStage::kApproach), stages.end());
  EXPECT_NE(std::find(stages.begin(), stages.end(), RecoveryStage::kAlign), stages.end());
  // The crude sample-and-hold flight loses a little against the exact model, never much.
  EXPECT_GT(d_min, 556.0 * 0.95);
  // Back on the plan line: plan tracking removes the cross-track offset the align stage leaves. Along the track
  // the UAV stays behind the re-timed plan by the extra length of the correction (the speed is constant).
  EXPECT_NEAR(own.p.y(), 0.0, 1.0);
  const Vec3 lag = g.plannedAt(200).position_m - own.p;
  EXPECT_GT(lag.x(), 0.0);
  EXPECT_LT(lag.x(), 2.0 * 50.0);
}

TEST(Guidance, HoldsHeadingWingsLevelUntilTheIntruderPasses) {
  const PlannedPath plan({0, 0, 0}, {50, 0, 0}, -0.03);
  Guidance g(paperParams(), plan, 1);
  Kinematic own{{0, 0, 0}, 50, 0, 0};
  bool held = false;
  for (int k = 0; k <= 120 && !held; ++k) {
    const IntruderState b{{6000 - 50.0 * k, 30, 0}, {-50, 0, 0}};
    const GuidanceOutput out = g.update(k, own.state(), std::span(&b, 1));
    if (out.holding) {
      held = true;
      EXPECT_NEAR(out.heading_rad, own.heading, 1e-12);
      EXPECT_NEAR(out.elevation_rad, own.elevation, 1e-12);
    }
    own.fly(out, 1.0);
  }
  EXPECT_TRUE(held);
}

TEST(Guidance, ResumePlanTurnsAtThePlannedRateAfterAvoidance) {
  GuidanceParams params = paperParams();
  params.after_avoidance = AfterAvoidance::kResumePlan;
  const PlannedPath plan({0, 0, 0}, {50, 0, 0}, -0.03);
  Guidance g(params, plan, 1);
  Kinematic own{{0, 0, 0}, 50, 0, 0};
  bool held = false;
  for (int k = 0; k <= 120 && !held; ++k) {
    const IntruderState b{{6000 - 50.0 * k, 30, 0}, {-50, 0, 0}};
    const GuidanceOutput out = g.update(k, own.state(), std::span(&b, 1));
    if (out.holding) {
      held = true;
      EXPECT_NEAR(wrapAngle(out.heading_rad - own.heading), -0.03, 1e-12);
    }
    own.fly(out, 1.0);
  }
  EXPECT_TRUE(held);
}

TEST(Guidance, SideIsLockedForTheEpisode) {
  // Snapshots of one episode in which the intruder passes alternately left and right of the ownship (at the origin,
  // flying +x). Unlocked, each decision turns away from the side the intruder passes on: right, left, right, ...
  // Locked, every command of the episode turns the way the first one did: right.
  Guidance g(paperParams(), PlannedPath({0, 0, 0}, {50, 0, 0}, 0.0), 1);
  const OwnshipState own{{0, 0, 0}, {50, 0, 0}};
  std::vector<IntruderAssessment> assessments(1);
  std::vector<int> priority(1);
  int flips = 0;  // samples at which the unlocked decision turns left: there the lock, not the geometry, decides
  for (int k = 0; k < 10; ++k) {
    const IntruderState b{{5000.0 - 100.0 * k, k % 2 == 0 ? 100.0 : -100.0, 0}, {-50, 0, 0}};
    const GuidanceOutput out = g.update(k, own, std::span(&b, 1));
    ASSERT_EQ(out.phase, Phase::kAvoiding) << "at t = " << k;
    ASSERT_EQ(out.mode, Mode::kHorizontal) << "at t = " << k;
    EXPECT_LT(out.heading_rad, 0.0) << "at t = " << k;
    const Decision unlocked = decide(own, std::span(&b, 1), g.params().avoidance, {}, assessments, priority);
    if (unlocked.command.heading_rad > 0.0) ++flips;
  }
  EXPECT_EQ(flips, 5);
}

}  // namespace
}  // namespace deconflict::core

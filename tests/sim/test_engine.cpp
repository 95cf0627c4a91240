// The flight engine: time base, observed nodes, the continuous closest approach, policies.
#include <deconflict/sim/engine.hpp>

// GCC 12 at -O2 reports a false -Wrestrict inside std::string's copy (GCC bug 105329) in the message helper below.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace deconflict::sim {
namespace {

// Flies straight on at the current heading, elevation and speed.
class Straight final : public Pilot {
 public:
  core::StrategyOutput decide(const core::StrategyInput& in) override {
    ++decisions;
    times.push_back(in.t_s);
    core::StrategyOutput out;
    out.heading_rad = headingOf(in.own.velocity_mps);
    out.elevation_rad = elevationOf(in.own.velocity_mps);
    out.speed_mps = in.own.velocity_mps.norm();
    for (const auto& b : in.intruders) ids.push_back(b.id);
    return out;
  }
  core::PlanSample plannedAt(double) const noexcept override { return {}; }
  int decisions = 0;
  std::vector<double> times;
  std::vector<int> ids;
};

// Records every event.
class Recorder final : public Observer {
 public:
  void onDecision(const DecisionView& d) override { decision_t.push_back(d.node->t_s); }
  void onNode(const NodeView& n) override {
    node_t.push_back(n.t_s);
    if (n.final) ++finals;
  }
  void onApproach(const ApproachView& a) override { approaches.push_back(a); }
  std::vector<double> decision_t, node_t;
  std::vector<ApproachView> approaches;
  int finals = 0;
};

Flight straightFlight(std::span<const IntruderSpec> intruders, double duration_s) {
  Flight f;
  f.own.position_m = Vec3::Zero();
  f.own.speed_mps = 50.0;
  f.t_sam_s = 1.0;
  f.duration_s = duration_s;
  f.intruders = intruders;
  return f;
}

// A constant-velocity intruder whose closest approach to the ownship (50 m/s along +x from the origin) is at
// t_ca with the miss vector (0, miss, 0): P_b(t) = P_a(t_ca) + miss - V_rel (t_ca - t)... built from t_ca directly.
IntruderSpec crossing(double t_ca_s, double miss_m, const Vec3& v_b_mps) {
  IntruderSpec b;
  b.id = "b";
  const Vec3 own_at_ca(50.0 * t_ca_s, 0.0, 0.0);
  const Vec3 v_rel = v_b_mps - Vec3(50.0, 0.0, 0.0);
  // The miss vector must be orthogonal to V_rel for the approach to be stationary there.
  Vec3 m = Vec3(0.0, 0.0, 1.0).cross(v_rel).normalized() * miss_m;
  b.motion.position_m = own_at_ca + m - v_b_mps * t_ca_s;
  b.motion.velocity_mps = v_b_mps;
  return b;
}

TEST(Engine, FixedStepObservesEveryStepAtExactTimes) {
  const std::vector<IntruderSpec> none;
  Straight s;
  Recorder r;
  Observer* obs[] = {&r};
  fly(straightFlight(none, 3.0), s, IntegrationPolicy::fixedStep(0.01, 100), obs);
  ASSERT_EQ(r.node_t.size(), 301u);
  for (std::size_t i = 0; i < r.node_t.size(); ++i) EXPECT_EQ(r.node_t[i], static_cast<double>(i) * 0.01);
  EXPECT_EQ(r.decision_t, (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_EQ(s.decisions, 3);
  EXPECT_EQ(r.finals, 1);
}

TEST(Engine, PerSampleObservesTheSamplesAndTheEnd) {
  const std::vector<IntruderSpec> none;
  Straight s;
  Recorder r;
  Observer* obs[] = {&r};
  fly(straightFlight(none, 4.0), s, IntegrationPolicy::perSample(1.0, {}), obs);
  EXPECT_EQ(r.node_t, (std::vector<double>{0.0, 1.0, 2.0, 3.0, 4.0}));
  EXPECT_EQ(r.decision_t, (std::vector<double>{0.0, 1.0, 2.0, 3.0}));
}

TEST(Engine, IntrudersCarryTheirIndexAsId) {
  std::vector<IntruderSpec> two{crossing(30.0, 100.0, {0.0, 40.0, 0.0}), crossing(40.0, 200.0, {-30.0, 0.0, 0.0})};
  two[1].id = "c";
  Straight s;
  fly(straightFlight(two, 2.0), s, IntegrationPolicy::perSample(1.0, {}), {});
  EXPECT_EQ(s.ids, (std::vector<int>{0, 1, 0, 1}));
}

// Between samples: a closest approach at t = 12.37 s, far from any node, found in continuous time to the miss of
// the straight-line geometry (exact: both move at constant velocity, so RK4 is exact too).
TEST(Engine, ClosestApproachBetweenSamplesIsExactForStraightLines) {
  for (const Vec3& v_b : {Vec3(0.0, 45.0, 0.0), Vec3(-60.0, 10.0, 3.0), Vec3(20.0, -35.0, -2.0)}) {
    const std::vector<IntruderSpec> one{crossing(12.37, 150.0, v_b)};
    Straight s;
    SeparationObserver sep(1);
    Recorder r;
    Observer* obs[] = {&sep, &r};
    fly(straightFlight(one, 30.0), s, IntegrationPolicy::perSample(1.0, {}), obs);
    EXPECT_NEAR(sep.dMin(), 150.0, 1e-6) << v_b.transpose();
    EXPECT_NEAR(sep.tDMin(), 12.37, 1e-5) << v_b.transpose();
    ASSERT_EQ(r.approaches.size(), 1u);
    EXPECT_EQ(r.approaches[0].sample, 12);  // the decision at t = 12 s is in force
    EXPECT_TRUE(sep.lossOfSeparation(150.000001));
    EXPECT_FALSE(sep.lossOfSeparation(149.99999));
  }
}

// The same approach under the fixed step: found inside the one 10 ms step that holds it, to the same miss.
TEST(Engine, FixedStepAndPerSampleAgreeOnTheContinuousMinimum) {
  const std::vector<IntruderSpec> one{crossing(20.004, 80.0, {-40.0, 5.0, 0.0})};
  double d[2];
  int k = 0;
  for (const IntegrationPolicy& p : {IntegrationPolicy::fixedStep(0.01, 100), IntegrationPolicy::perSample(1.0, {})}) {
    Straight s;
    SeparationObserver sep(1);
    Observer* obs[] = {&sep};
    fly(straightFlight(one, 40.0), s, p, obs);
    d[k++] = sep.dMin();
  }
  EXPECT_NEAR(d[0], 80.0, 1e-6);
  EXPECT_NEAR(d[1], 80.0, 1e-6);
}

// A receding intruder: no approach event, d_min at the start.
TEST(Engine, RecedingIntruderHasNoApproachEvent) {
  IntruderSpec b;
  b.id = "b";
  b.motion.position_m = Vec3(-1000.0, 0.0, 0.0);
  b.motion.velocity_mps = Vec3(-10.0, 0.0, 0.0);
  const std::vector<IntruderSpec> one{b};
  Straight s;
  SeparationObserver sep(1);
  Recorder r;
  Observer* obs[] = {&sep, &r};
  fly(straightFlight(one, 10.0), s, IntegrationPolicy::perSample(1.0, {}), obs);
  EXPECT_TRUE(r.approaches.empty());
  EXPECT_EQ(sep.dMin(), 1000.0);
  EXPECT_EQ(sep.tDMin(), 0.0);
}

TEST(Engine, NoIntrudersMeansInfiniteDMin) {
  const std::vector<IntruderSpec> none;
  Straight s;
  SeparationObserver sep(0);
  Observer* obs[] = {&sep};
  fly(straightFlight(none, 5.0), s, IntegrationPolicy::perSample(1.0, {}), obs);
  EXPECT_TRUE(std::isinf(sep.dMin()));
  EXPECT_EQ(sep.dMinIntruder(), -1);
  EXPECT_FALSE(sep.lossOfSeparation(500.0));
}

TEST(Engine, LaggedResponseShortensThePerSampleSteps) {
  model::FixedWingLimits lim;
  EXPECT_EQ(IntegrationPolicy::perSample(1.0, lim).steps_per_sample, 2);
  lim.t_phi_s = 0.5;
  EXPECT_EQ(IntegrationPolicy::perSample(1.0, lim).steps_per_sample, 4);
  lim.t_theta_s = 0.1;
  const IntegrationPolicy p = IntegrationPolicy::perSample(1.0, lim);
  EXPECT_EQ(p.steps_per_sample, 20);
  EXPECT_DOUBLE_EQ(p.step_s * p.steps_per_sample, 1.0);
}

TEST(Engine, InvalidPolicyOrFlightThrowsNamingTheField) {
  const std::vector<IntruderSpec> none;
  Straight s;
  const std::span<Observer* const> no;
  auto message = [&](const Flight& f, const IntegrationPolicy& p) {
    try {
      fly(f, s, p, no);
    } catch (const PreconditionError& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message(straightFlight(none, 5.0), {0.3, 2, false}).find("must equal t_sam_s"), std::string::npos);
  EXPECT_NE(message(straightFlight(none, 5.0), {0.5, 0, false}).find("steps_per_sample = 0"), std::string::npos);
  EXPECT_NE(message(straightFlight(none, 5.0), {-0.5, 2, false}).find("step_s"), std::string::npos);
  Flight bad = straightFlight(none, -1.0);
  EXPECT_NE(message(bad, IntegrationPolicy::perSample(1.0, {})).find("duration_s"), std::string::npos);
  bad = straightFlight(none, 5.0);
  bad.t0_s = std::nan("");
  EXPECT_NE(message(bad, IntegrationPolicy::perSample(1.0, {})).find("t0_s"), std::string::npos);
  bad = straightFlight(none, 5.0);
  bad.own.speed_mps = 0.0;
  EXPECT_NE(message(bad, IntegrationPolicy::perSample(1.0, {})).find("speed"), std::string::npos);
}

TEST(Engine, StartsAtT0) {
  const std::vector<IntruderSpec> none;
  Straight s;
  Recorder r;
  Observer* obs[] = {&r};
  Flight f = straightFlight(none, 2.0);
  f.t0_s = 17.0;
  fly(f, s, IntegrationPolicy::perSample(1.0, {}), obs);
  EXPECT_EQ(r.node_t, (std::vector<double>{17.0, 18.0, 19.0}));
}

TEST(IntegrationPolicy, DescribesItself) {
  EXPECT_EQ(IntegrationPolicy::perSample(1.0, {}).describe(),
            "RK4, 2 steps per t_sam, observed at the samples, closest approach in continuous time");
  EXPECT_EQ(IntegrationPolicy::fixedStep(0.01, 100).describe(),
            "RK4, 100 steps per t_sam, observed at every step, closest approach in continuous time");
}

}  // namespace
}  // namespace deconflict::sim

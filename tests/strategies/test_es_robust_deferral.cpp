// es-robust deciding later (EsRobustParams::defer_periods, robust::Planner::solveDeferred; docs/robust.md section 4,
// "Deciding later"): a manoeuvre is deferred only while a resolution from the deferral's end is clear against the
// decision's set.
#include "test_support.hpp"

#include <deconflict/encounters/generator.hpp>
#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/strategies/es_robust.hpp>
#include <deconflict/strategies/registry.hpp>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace deconflict::strategies {
namespace {

const std::string kSource = DECONFLICT_SOURCE_DIR;
using testing::RandomState;
using testing::randomState;

// The composite path written out from the predictor's public pieces: `way_back` held for `samples` samples
// (OwnshipPredictor::step), then `c` held to the horizon (OwnshipPredictor::hold), and its margin over the set by
// clearance() of each prediction, less A_t. Still air (the random states have no wind).
double compositeMargin(const robust::Planner& planner, const robust::OwnshipKinematics& start,
                       const robust::HoldCommand& way_back, const robust::HoldCommand& c, std::size_t samples) {
  const robust::OwnshipPredictor& predictor = planner.predictor();
  const std::size_t nodes = planner.nodes();
  robust::SampledPath composite(nodes, planner.scratch().ds()), rest(nodes, planner.scratch().ds());
  composite.resize(nodes);
  robust::OwnshipKinematics s = start;
  composite.position(0) = s.position_m;
  composite.velocity(0) = s.velocity_mps;
  for (std::size_t k = 1; k <= samples; ++k) {
    s = predictor.step(s, way_back);
    composite.position(k) = s.position_m;
    composite.velocity(k) = s.velocity_mps;
  }
  predictor.hold(s, c, nodes - samples, rest);
  for (std::size_t k = samples; k < nodes; ++k) {
    composite.position(k) = rest.position(k - samples);
    composite.velocity(k) = rest.velocity(k - samples);
  }
  double worst = std::numeric_limits<double>::infinity();
  for (const robust::IntruderPrediction& b : planner.predictions()) worst = std::min(worst, robust::clearance(composite, b).value_m);
  return worst - planner.alert();
}

// Over thousands of seeded states, whenever es-robust defers: the way back it flies is itself in conflict (a
// deferral is of a manoeuvre the set asks for), and the resolution it relied on, flown after the way back's command
// for the deferral, keeps every tube at or beyond A_t (margin >= 0, the planner's clear), at the boundary (<= 1e-6 m)
// when it is a change; checked on the composite path built here, not by the planner's margin. Where no resolution
// from the deferral's end is clear, it does not defer. Both happen, and the prefix matters: the same command held
// from now has another margin.
TEST(EsRobustDeferral, ADeferredResolutionIsClearFromTheDeferralsEnd) {
  for (const int periods : {1, 2}) {
    std::mt19937_64 rng(71 + static_cast<unsigned>(periods));
    int deferred = 0, refused = 0, changes = 0, kept = 0, prefix_matters = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      RandomState r = randomState(rng);
      r.context.strategy_params["es-robust"]["defer_periods"] = static_cast<double>(periods);
      EsRobustStrategy s(r.context);
      core::StrategyOutput out;
      for (const auto& in : r.inputs) out = s.decide(in);
      const EsRobustTelemetry& tm = s.telemetry();
      if (!tm.deferred) {
        if (out.phase == core::Phase::kAvoiding && out.status == core::Status::kOk && !s.telemetry().plan.at_reference &&
            tm.deferred_plan.status == core::Status::kInfeasible)
          ++refused;
        continue;
      }
      ++deferred;
      EXPECT_NE(out.phase, core::Phase::kAvoiding) << "trial " << trial;
      EXPECT_TRUE(out.conflict) << "trial " << trial;
      EXPECT_LT(tm.return_margin_m, 0.0) << "trial " << trial;
      EXPECT_EQ(tm.deferred_plan.status, core::Status::kOk) << "trial " << trial;
      const core::StrategyInput& last = r.inputs.back();
      const robust::OwnshipKinematics start = robust::kinematicsOf(last.own.position_m, last.own.velocity_mps, 0.0);
      const robust::HoldCommand way_back{out.heading_rad, out.elevation_rad, out.speed_mps};
      const robust::HoldCommand& c = tm.deferred_plan.command;
      const double m = compositeMargin(s.planner(), start, way_back, c, static_cast<std::size_t>(periods));
      EXPECT_GE(m, 0.0) << "trial " << trial;
      EXPECT_NEAR(s.planner().deferredMargin(start, way_back, c), m, 1e-6) << "trial " << trial;
      // A change the search resolved at this decision is at the boundary; the last decision's, kept while clear
      // (one evaluation), is clear.
      if (!tm.deferred_plan.at_reference && tm.deferred_plan.evaluations > 1) {
        ++changes;
        EXPECT_LE(m, 1e-6) << "trial " << trial;
      }
      kept += tm.deferred_plan.evaluations == 1 && !tm.deferred_plan.at_reference ? 1 : 0;
      prefix_matters += std::abs(s.planner().holdMargin(start, c) - m) > 1.0 ? 1 : 0;
    }
    std::printf("defer %d period(s): %d deferred (%d on a change resolved, %d on the last one's kept), %d refused, %d where "
                "the prefix moves the margin by > 1 m\n",
                periods, deferred, changes, kept, refused, prefix_matters);
    EXPECT_GT(deferred, 300) << periods;
    EXPECT_GT(changes, 200) << periods;
    EXPECT_GT(kept, 200) << periods;
    EXPECT_GT(refused, 50) << periods;
    EXPECT_GT(prefix_matters, deferred / 2) << periods;
  }
}

// Head-on, exact constant-velocity reports: far out the manoeuvre waits; closer in, where a resolution is clear now
// but none from a decision period later, es-robust manoeuvres at once. The deferral can say no.
TEST(EsRobustDeferral, ItManoeuvresAtOnceWhenWaitingWouldLeaveNoResolution) {
  bool waited_far = false, refused_near = false;
  for (double range = 6000.0; range >= 600.0; range -= 100.0) {
    StrategyContext c = testing::context(Vec3::Zero(), Vec3(50.0, 0.0, 0.0), 1);
    c.strategy_params["es-robust"]["defer_periods"] = 1.0;
    EsRobustStrategy s(c);
    core::StrategyOutput out;
    for (int k = 0; k < 3; ++k) {
      const Vec3 own = Vec3(50.0, 0.0, 0.0) * k, b = Vec3(range - 50.0 * k, 0.0, 0.0);
      const std::vector<core::IntruderState> reports{{b, Vec3(-50.0, 0.0, 0.0), 1}};
      out = s.decide(testing::input(k, own, Vec3(50.0, 0.0, 0.0), reports));
    }
    if (range >= 5000.0) {
      EXPECT_TRUE(s.telemetry().deferred) << range;
      waited_far = waited_far || s.telemetry().deferred;
    }
    if (!s.telemetry().deferred && out.phase == core::Phase::kAvoiding && out.status == core::Status::kOk) {
      refused_near = true;
      EXPECT_EQ(s.telemetry().deferred_plan.status, core::Status::kInfeasible) << range;
    }
  }
  EXPECT_TRUE(waited_far);
  EXPECT_TRUE(refused_near);
}

// es-robust flown, with whether any of its decisions deferred a manoeuvre.
class Watch final : public sim::Pilot {
 public:
  explicit Watch(std::unique_ptr<Strategy> inner) : inner_(std::move(inner)) {}
  core::StrategyOutput decide(const core::StrategyInput& input) override {
    const core::StrategyOutput out = inner_->decide(input);
    deferred = deferred || robust().telemetry().deferred;
    return out;
  }
  core::PlanSample plannedAt(double t_s) const noexcept override { return inner_->plannedAt(t_s); }
  Vec3 plannedPositionAt(double t_s) const noexcept override { return inner_->plannedPositionAt(t_s); }
  const EsRobustStrategy& robust() const { return dynamic_cast<const EsRobustStrategy&>(*inner_); }
  bool deferred = false;

 private:
  std::unique_ptr<Strategy> inner_;
};

// Exact constant-velocity intruders (the default encounter model with every intruder unaccelerated, perfect
// sensing): with the deferral, every encounter still ends with the closest approach at or beyond r_safe, as without.
TEST(EsRobustDeferral, ConstantVelocityIntrudersAreStillMissedByTheThreshold) {
  encounters::EncounterModel model = io::loadEncounterModel(kSource + "/scenarios/encounters/default.yaml");
  model.motion_weights = {1.0, 0.0, 0.0, 0.0, 0.0};
  int deferred_encounters = 0;
  double worst = std::numeric_limits<double>::infinity();
  for (std::uint64_t index = 0; index < 300; ++index) {
    encounters::Encounter e = encounters::generateEncounter(model, 1, index);
    e.scenario.strategy_params["es-robust"]["defer_periods"] = 1.0;
    Watch watch(makeStrategy("es-robust", e.scenario));
    ASSERT_EQ(watch.robust().params().defer_periods, 1);
    const eval::Outcome o = eval::flyEncounter(e.scenario, watch);
    EXPECT_FALSE(o.loss_of_separation) << "encounter " << index << " d_min " << o.d_min_m;
    worst = std::min(worst, o.d_min_m / e.scenario.guidance.avoidance.r_safe_m);
    deferred_encounters += watch.deferred ? 1 : 0;
  }
  std::printf("constant-velocity encounters: %d of 300 deferred a manoeuvre; least d_min / r_safe %.4f\n", deferred_encounters, worst);
  EXPECT_GE(worst, 1.0);
  EXPECT_GT(deferred_encounters, 100);
}

// The deferral's buffers are sized when the strategy is built: its decisions, deferring and not, allocate nothing
// (ideal and lagged airframes, the sphere and do365).
TEST(EsRobustDeferral, DeferringDecisionsDoNotAllocate) {
  for (const double t_phi : {0.0, 0.5}) {
    for (const core::WellClearVolume& volume : {core::WellClearVolume::sphere(556.0), core::WellClearVolume::do365()}) {
      StrategyContext c = testing::context(Vec3::Zero(), Vec3(51.5, 0, 0), 3);
      c.well_clear = volume;
      c.limits.t_phi_s = t_phi;
      c.strategy_params["es-robust"]["defer_periods"] = 2.0;
      EsRobustStrategy s(c);
      const std::vector<core::IntruderState> b{{Vec3(5000, 100, 0), Vec3(-51.5, 0, 0), 1},
                                               {Vec3(3500, -2500, 0), Vec3(0, 51.5, 0), 2},
                                               {Vec3(-500, 2500, 100), Vec3(10, -50, -1), 3}};
      const auto reports = [&](int k) {
        std::vector<core::IntruderState> r = b;
        for (core::IntruderState& x : r) x.position_m += x.velocity_mps * k;
        return r;
      };
      std::vector<std::vector<core::IntruderState>> inputs;
      for (int k = 0; k < 40; ++k) inputs.push_back(reports(k));
      (void)s.decide(testing::input(0.0, Vec3::Zero(), Vec3(51.5, 0, 0), inputs[0]));
      int deferred = 0, avoiding = 0;
      g_allocations = 0;
      g_counting = true;
      for (int k = 1; k < 40; ++k) {
        const core::StrategyOutput out = s.decide(testing::input(k, Vec3(51.5 * k, 0, 0), Vec3(51.5, 0, 0), inputs[static_cast<std::size_t>(k)]));
        deferred += s.telemetry().deferred ? 1 : 0;
        avoiding += out.phase == core::Phase::kAvoiding ? 1 : 0;
      }
      g_counting = false;
      EXPECT_EQ(g_allocations.load(), 0) << "t_phi " << t_phi << " " << core::toString(volume.kind);
      EXPECT_GT(deferred, 3) << "t_phi " << t_phi << " " << core::toString(volume.kind);
      EXPECT_GT(avoiding, 0) << "t_phi " << t_phi << " " << core::toString(volume.kind);
    }
  }
}

TEST(EsRobustDeferral, TheParameterIsListedWhenSetAndABadOneIsNamed) {
  StrategyContext c = testing::context();
  EXPECT_EQ(EsRobustStrategy(c).planner().deferral(), 0.0);
  for (const auto& [name, value] : EsRobustStrategy(c).parameters()) EXPECT_NE(name, "defer_periods");  // the bytes of every summary kept
  c.strategy_params["es-robust"]["defer_periods"] = 2.0;
  const EsRobustStrategy s(c);
  EXPECT_EQ(s.planner().deferral(), 2.0);
  bool listed = false;
  for (const auto& [name, value] : s.parameters()) listed = listed || name == "defer_periods";
  EXPECT_TRUE(listed);
  c.strategy_params["es-robust"]["defer_periods"] = 60.0;
  const std::string what = testing::invalidArgumentMessage([&] { (void)EsRobustStrategy(c); });
  EXPECT_NE(what.find("defer_periods = 60 (60 s) must be below horizon_s = 60"), std::string::npos) << what;
  c.strategy_params["es-robust"]["defer_periods"] = 1.5;
  EXPECT_THROW((void)EsRobustStrategy(c), std::invalid_argument);
}

}  // namespace
}  // namespace deconflict::strategies

// es-robust against es-robust: encounters of the default model flown with every aircraft equipped (sweep
// --equipage all) that es-robust lost before its set took an intruder's manoeuvre as one that may end or go on
// (docs/swarm.md section 8.2; docs/safety.md, "Every aircraft equipped"), and the destination of a route flown to
// after an avoidance that carried the aircraft past it (docs/swarm.md section 6.2.2: the symmetric swaps).
#include "test_support.hpp"
#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/strategies/es_robust.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <span>
#include <string>
#include <vector>

namespace deconflict::strategies {
namespace {

const std::string kSource = DECONFLICT_SOURCE_DIR;

// Seed 1 of scenarios/encounters/default.yaml: every one of these lost separation with every aircraft equipped
// (the ownship's d_min 0.23 to 1.00 r_safe; 1 to 3 intruders, all five motions among them), each aircraft's tube
// of the others kilometres wide within 25 s of the loss and, in 96 % of their decisions, without the straight line
// an intruder flies when it ends its turn. None is lost with the ownship alone equipped.
constexpr std::uint64_t kLostBefore[] = {45, 135, 139, 215, 222, 258, 278, 315, 351, 416, 485, 527, 663, 719, 1008, 1252};

// Seed 1 of the default model again, two aircraft each, lost with every aircraft equipped after the fix above and
// kept apart with the ownship alone (the 100,000-encounter sweep of docs/swarm.md section 8.1): shallow losses, d_min
// 0.990 to 0.9995 r_safe at c_r of 0 to 0.5 %, where both aircraft resolved to the edge of their prediction of the
// other at the same sample and the other's own change carried it a few metres past; kept apart since an intruder
// seen changing its manoeuvre may change it again within the decision period at the airframe's limits (section 8.3).
constexpr std::uint64_t kLostAtTheEdge[] = {811, 3946, 5966, 7293, 15819, 16966, 23578, 33806, 52862, 68391, 90953, 97902};

void expectKeptApart(std::span<const std::uint64_t> indices) {
  eval::SweepSpec spec;
  spec.model = io::loadEncounterModel(kSource + "/scenarios/encounters/default.yaml");
  spec.seed = 1;
  spec.encounters = 1;
  spec.strategies = {"es-robust"};
  spec.equipage = eval::Equipage::kAll;
  spec.with_own = true;
  for (const std::uint64_t index : indices) {
    std::vector<eval::SweepRecord> records;
    (void)eval::sweepEncounter(spec, index, records);
    ASSERT_EQ(records.size(), 1U);
    const eval::SweepRecord& r = records[0];
    EXPECT_FALSE(r.outcome.loss_of_separation) << "encounter " << index << ": d_min " << r.outcome.d_min_m << " m, r_safe "
                                               << r.r_safe_m << " m";
    EXPECT_EQ(r.equipped_pair_losses, 0U) << "encounter " << index << " of " << r.equipped_pairs << " pairs";
    EXPECT_FALSE(r.own_loss_of_separation) << "encounter " << index << " flown with the ownship alone equipped";
  }
}

TEST(EsRobustReciprocal, EncountersLostWithEveryAircraftEquippedAreKeptApart) { expectKeptApart(kLostBefore); }

TEST(EsRobustReciprocal, TwoAircraftResolvingToTheEdgeOfEachOthersPredictionAtOneSampleKeepApart) {
  expectKeptApart(kLostAtTheEdge);
}

// Flies es-robust alone (no traffic) from `start` heading east at 50 m/s, its plan the route from the origin to
// (2000, 0) at 1000 m, through model::FixedWing (ideal response, 10 ms steps) for 120 s; the least distance to the
// destination over the flight.
double closestToDestination(const Vec3& start) {
  const Vec3 destination(2000.0, 0.0, 1000.0);
  StrategyContext c = testing::context(Vec3(0.0, 0.0, 1000.0), Vec3(50.0, 0.0, 0.0), 1);
  c.plan = core::PlannedPath::route(Vec3(0.0, 0.0, 1000.0), {destination}, 50.0);
  EsRobustStrategy s(c);
  model::FixedWingState x0;
  x0.position_m = start;
  x0.speed_mps = 50.0;
  model::FixedWing uav(c.limits, 1.0, x0);
  double closest = (start - destination).norm();
  for (int k = 0; k < 120; ++k) {
    core::StrategyInput in = testing::input(k, uav.state().position_m, uav.groundVelocity(), {});
    in.bank_rad = uav.state().bank_rad;
    const core::StrategyOutput out = s.decide(in);
    uav.setCommand(out.heading_rad, out.elevation_rad, out.speed_mps);
    for (int j = 0; j < 100; ++j) {
      uav.step(0.01);
      closest = std::min(closest, (uav.state().position_m - destination).norm());
    }
  }
  return closest;
}

// An aircraft abeam of its destination or past it, off its last leg (where an avoidance leaves it), flies to the
// destination: within one decision's flight of it (50 m), or over it. Before, its way back was the route's law, which
// past the last waypoint follows the last leg on (core::PlannedPath::route) and never came nearer than where it
// started, 400 m off. Where the destination lies inside the turn circle on its side (170 m ahead and to the right at
// a 286 m turn radius) the aircraft flies on until it is out, then turns back to it, rather than orbiting it.
TEST(EsRobustDestination, AnAircraftCarriedPastItsDestinationTurnsBackToIt) {
  EXPECT_LT(closestToDestination(Vec3(2300.0, 400.0, 1000.0)), 50.0);   // past it, 400 m to the left
  EXPECT_LT(closestToDestination(Vec3(2000.0, -600.0, 1000.0)), 50.0);  // abeam, 600 m to the right
  EXPECT_LT(closestToDestination(Vec3(1900.0, 150.0, 1000.0)), 50.0);   // inside the right turn circle
  // On the last leg, not displaced: the route is flown as before, over the destination.
  EXPECT_LT(closestToDestination(Vec3(500.0, 0.0, 1000.0)), 1.0);
}

}  // namespace
}  // namespace deconflict::strategies

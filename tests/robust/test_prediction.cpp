// Prediction over a set: tube containment, the clearance against a brute-force minimum, the ownship predictor
// against the fixed-wing model it stands for.
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/model/intruder_motion.hpp>
#include <deconflict/recorded.hpp>
#include <deconflict/robust/planner.hpp>
#include <deconflict/robust/prediction.hpp>
#include <deconflict/robust/tracker.hpp>

#include "seeded_lagged_holds.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::robust {
namespace {

MotionEstimate straightEstimate(const Vec3& p, const Vec3& v) {
  MotionEstimate e;
  e.position_m = p;
  e.velocity_mps = v;
  e.ca_velocity_mps = v;
  e.horizontal_speed_mps = std::hypot(v.x(), v.y());
  e.heading_rad = headingOf(v);
  e.climb_rate_mps = v.z();
  e.reports = 5;
  return e;
}

// The containment test: the true path of an intruder whose acceleration departs from its model's within
// the tube's bounds (a_h horizontally, a_v vertically, the velocity departure within dv_h, dv_v) stays inside the
// predicted tube, over thousands of seeded departures that switch direction at random times.
TEST(Tube, TruePathsWithinTheBoundsStayInside) {
  const TubeParams tube;  // the defaults
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0), when(0.5, 8.0);
  const double h = 0.01;
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // The departure from the model path: an acceleration of random direction, at the bound or below, whose
    // direction and size change at random times; the accumulated velocity departure is clipped at its bound.
    Vec3 dp = Vec3::Zero(), dv = Vec3::Zero(), a = Vec3::Zero();
    double next = 0.0;
    double worst = 0.0;
    for (int k = 1; k <= 6000; ++k) {
      const double s = k * h;
      if (s >= next) {
        const Vec3 dir(u(rng), u(rng), 0.0);
        const double ah = tube.horizontal_acceleration_mps2 * std::min(1.0, 0.5 + std::abs(u(rng)));
        a = dir.norm() > 0 ? Vec3(Vec3(dir.x(), dir.y(), 0.0).normalized() * ah) : Vec3(Vec3::Zero());
        a.z() = tube.vertical_acceleration_mps2 * (u(rng) > 0 ? 1.0 : -1.0) * std::min(1.0, std::abs(u(rng)) + 0.3);
        next = s + when(rng);
      }
      const Vec3 dv_before = dv;
      dv += a * h;
      // Keep the velocity departure inside its bounds (horizontal norm, vertical size).
      const double vh = std::hypot(dv.x(), dv.y());
      if (vh > tube.horizontal_velocity_mps) {
        dv.x() *= tube.horizontal_velocity_mps / vh;
        dv.y() *= tube.horizontal_velocity_mps / vh;
      }
      dv.z() = std::clamp(dv.z(), -tube.vertical_velocity_mps, tube.vertical_velocity_mps);
      dp += 0.5 * (dv_before + dv) * h;  // trapezoidal: exact for a constant acceleration
      worst = std::max(worst, dp.norm() / deviationRadius(tube, s));
      ++checked;
    }
    EXPECT_LE(worst, 1.0 + 1e-9) << "trial " << trial;
  }
  EXPECT_EQ(checked, 2000 * 6000);
}

TEST(Tube, RadiusGrowsQuadraticallyThenLinearly) {
  TubeParams tube;
  tube.vertical_acceleration_mps2 = 0.0;
  EXPECT_DOUBLE_EQ(deviationRadius(tube, 4.0), 0.5 * 0.5 * 16.0);
  EXPECT_DOUBLE_EQ(deviationRadius(tube, 10.0), 0.5 * 0.5 * 100.0);    // dv / a = 10 s
  EXPECT_DOUBLE_EQ(deviationRadius(tube, 30.0), 5.0 * (30.0 - 5.0));   // linear beyond
  MotionEstimate e = straightEstimate(Vec3::Zero(), Vec3(50, 0, 0));
  e.position_sigma_m = 10.0;
  e.velocity_sigma_mps = 1.0;
  const TubeRadius r = tubeRadius(tube, e, 30.0);
  EXPECT_DOUBLE_EQ(r.r_m, 125.0 + 2.0 * (10.0 + 30.0));
  EXPECT_DOUBLE_EQ(r.rate_mps, 5.0 + 2.0 * 1.0);
}

// The least of |P_a - P_b| - r over the predicted geometry (the Hermite curves) by a scan at 1 ms from 0 to
// `horizon_ms`.
double scannedClearance(const SampledPath& own, const IntruderPrediction& b, const TubeParams& tube, const MotionEstimate& e,
                        int horizon_ms) {
  double least = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= horizon_ms; ++k) {
    const double s = k * 1e-3;
    Vec3 pa, va, pb, vb;
    own.at(s, pa, va);
    b.path.at(s, pb, vb);
    least = std::min(least, (pa - pb).norm() - tubeRadius(tube, e, s).r_m);
  }
  return least;
}

// Model m's prediction of e over `nodes` nodes `ds` apart.
IntruderPrediction predicted(const MotionEstimate& e, std::size_t m, const TubeParams& tube, const NodeTables& tables,
                             std::size_t nodes, double ds) {
  IntruderPrediction b;
  b.path = SampledPath(nodes, ds);
  b.tube.resize(nodes);
  predictIntruder(e, static_cast<MotionModel>(m), tube, tables, nodes, b);
  return b;
}

// Seeded crossings for the brute-force clearance tests, nodes `ds` apart: the ownship from the origin at 50 m/s holding
// a random heading and climb change, an intruder from (x +- dx, +- dy) at 40-80 m/s towards it with a random turn
// and acceleration. Each of `trials` compares every model's clearance (CV's alone from trial `all_models` on: the
// dense scan is slow) with the 1 ms scan of its geometry over the whole horizon; returns how many were compared.
int compareWithScans(std::mt19937_64& rng, double ds, std::size_t nodes, double x, double dx, double dy, int trials,
                     int all_models) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const model::FixedWingLimits limits;
  const OwnshipPredictor predictor(limits, ds, nodes, 1);
  NodeTables tables;
  const TubeParams tube;
  tables.build(nodes, ds, 20.0, tube);
  const int horizon_ms = static_cast<int>(std::lround(static_cast<double>(nodes - 1) * ds * 1e3));
  int checked = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const OwnshipKinematics own = kinematicsOf(Vec3::Zero(), velocityFrom(50.0, 0.0, 0.0), 0.0);
    SampledPath path(nodes, ds);
    predictor.hold(own, {degToRad(60.0) * u(rng), degToRad(10.0) * u(rng), 50.0}, nodes, path);
    MotionEstimate e = straightEstimate(Vec3(x + dx * u(rng), dy * u(rng), 100.0 * u(rng)),
                                        Vec3(-60.0 + 20.0 * u(rng), 30.0 * u(rng), 3.0 * u(rng)));
    e.turn_rate_rad_s = degToRad(4.0) * u(rng);
    e.acceleration_mps2 = Vec3(u(rng), u(rng), 0.2 * u(rng));
    e.acceleration_persistence_s = 20.0;
    for (std::size_t m = 0; m < kMotionModels; ++m) {
      const IntruderPrediction b = predicted(e, m, tube, tables, nodes, ds);
      const Clearance c = clearance(path, b);
      const double brute = scannedClearance(path, b, tube, e, horizon_ms);
      EXPECT_LE(c.value_m, brute + 1e-7) << "ds " << ds << " trial " << trial << " model " << m;
      // The scan's 1 ms grid overshoots a minimum by under f'' (0.5 ms)^2 / 2, micrometres.
      EXPECT_GE(c.value_m, brute - 1e-4) << "ds " << ds << " trial " << trial << " model " << m;
      ++checked;
      if (trial >= all_models) break;
    }
  }
  return checked;
}

// The clearance is the minimum of |P_a - P_b| - r over the predicted geometry (the Hermite curves): a dense scan
// of that geometry never finds a smaller value, and none is more than the scan's resolution above it, over random
// crossing geometries.
TEST(Clearance, EqualsABruteForceMinimumOfThePredictedGeometry) {
  std::mt19937_64 rng(99);
  EXPECT_EQ(compareWithScans(rng, 1.0, 61, 2500.0, 1000.0, 1500.0, 500, 20), 20 * 3 + 480);
}

// The same at node spacings other than the planner's 1 s (the refinement's point is (s - s_j) / ds of its interval,
// which at 1 s it takes without the division): half a second and two seconds, over a 30 s horizon. Fails if a
// spacing's refinement takes the fraction of another.
TEST(Clearance, EqualsABruteForceMinimumAtOtherNodeSpacings) {
  std::mt19937_64 rng(98);
  int checked = 0;
  for (const double ds : {0.5, 2.0}) {
    const std::size_t nodes = static_cast<std::size_t>(std::lround(30.0 / ds)) + 1;
    checked += compareWithScans(rng, ds, nodes, 1500.0, 500.0, 800.0, 40, 10);
  }
  EXPECT_EQ(checked, 2 * (10 * 3 + 30));
}

// The refinement's tube with exact reports (no sigma, k finite: refineMinimum's inline deviation bound) is
// tubeRadius's, bit for bit: clearance() of such an estimate equals, value and time, that of a twin whose position
// sigma is the least denormal (tubeRadius itself: its sigma term rounds away at every point refined), over crossings
// with ages, raised (misfit) deviation bounds and k = 0, 2 and 3; 1 s and 0.5 s nodes. And every refined answer is
// the formula at its time: |P_a(s) - P_b(s)| - tubeRadius(s), with the estimate's sigmas or without.
TEST(Clearance, RefinedTubesWithExactReportsAreTubeRadiusBitForBit) {
  std::mt19937_64 rng(1414);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  const model::FixedWingLimits limits;
  int refined = 0, aged = 0, compared = 0;
  for (const double ds : {1.0, 0.5}) {
    const std::size_t nodes = ds == 1.0 ? 61 : 81;
    const OwnshipPredictor predictor(limits, ds, nodes, 1);
    NodeTables tables;
    tables.build(nodes, ds, 20.0, TubeParams{});
    for (int trial = 0; trial < 400; ++trial) {
      SampledPath path(nodes, ds);
      predictor.hold(kinematicsOf(Vec3::Zero(), velocityFrom(50.0, 0.0, 0.0), 0.0),
                     {degToRad(60.0) * u(rng), degToRad(10.0) * u(rng), 50.0}, nodes, path);
      MotionEstimate e = straightEstimate(Vec3(2000.0 + 800.0 * u(rng), 1000.0 * u(rng), 100.0 * u(rng)),
                                          Vec3(-60.0 + 20.0 * u(rng), 30.0 * u(rng), 3.0 * u(rng)));
      e.turn_rate_rad_s = degToRad(4.0) * u(rng);
      e.acceleration_mps2 = Vec3(u(rng), u(rng), 0.2 * u(rng));
      e.ca_velocity_mps = e.velocity_mps;
      e.acceleration_persistence_s = 20.0;
      if (trial % 3 == 1) e.age_s = 2.0 * pos(rng);
      const bool sigmas = trial % 5 == 4;  // the formula's check with sigmas (no twin)
      if (sigmas) {
        e.position_sigma_m = 5.0 * pos(rng);
        e.velocity_sigma_mps = pos(rng);
        e.acceleration_sigma_mps2 = 0.3 * pos(rng);
      }
      TubeParams tube;
      tube.sigma_scale = trial % 4 == 0 ? 0.0 : (trial % 4 == 1 ? 3.0 : 2.0);
      if (trial % 4 == 2) {
        tube.horizontal_acceleration_mps2 = 6.0 * pos(rng);
        tube.vertical_acceleration_mps2 = 3.0 * pos(rng);
      }
      MotionEstimate twin = e;
      twin.position_sigma_m = std::numeric_limits<double>::denorm_min();
      for (std::size_t m = 0; m < kMotionModels; ++m) {
        const IntruderPrediction b = predicted(e, m, tube, tables, nodes, ds);
        const Clearance c = clearance(path, b);
        if (c.s == std::floor(c.s / ds) * ds) continue;  // a node's: not refined
        ++refined;
        aged += e.age_s > 0.0 ? 1 : 0;
        Vec3 pa, va, pb, vb;
        path.at(c.s, pa, va);
        b.path.at(c.s, pb, vb);
        EXPECT_NEAR(c.value_m, (pa - pb).norm() - tubeRadius(b.tube_params, e, static_cast<MotionModel>(m), c.s).r_m, 1e-9)
            << "ds " << ds << " trial " << trial << " model " << m;
        if (sigmas) continue;
        IntruderPrediction b_twin = b;
        b_twin.estimate = &twin;
        const Clearance t = clearance(path, b_twin);
        EXPECT_EQ(c.value_m, t.value_m) << "ds " << ds << " trial " << trial << " model " << m;
        EXPECT_EQ(c.s, t.s) << "ds " << ds << " trial " << trial << " model " << m;
        ++compared;
      }
    }
  }
  EXPECT_GT(refined, 1500);
  EXPECT_GT(aged, 400);
  EXPECT_GT(compared, 1200);
  std::printf("refined answers: %d (%d aged), %d compared with their twins\n", refined, aged, compared);
}

// With a cutoff the value is exact below it and only a lower bound above it.
TEST(Clearance, CutoffKeepsTheValueExactBelowIt) {
  const model::FixedWingLimits limits;
  const OwnshipPredictor predictor(limits, 1.0, 61, 1);
  NodeTables tables;
  tables.build(61, 1.0, 20.0, {});
  SampledPath path(61, 1.0);
  predictor.hold(kinematicsOf(Vec3::Zero(), Vec3(50, 0, 0), 0.0), {0.0, 0.0, 50.0}, 61, path);
  IntruderPrediction b;
  b.path = SampledPath(61, 1.0);
  b.tube.resize(61);
  const MotionEstimate e = straightEstimate(Vec3(3000, 400, 0), Vec3(-50, 0, 0));
  predictIntruder(e, MotionModel::kConstantVelocity, {}, tables, 61, b);
  const Clearance exact = clearance(path, b);
  EXPECT_EQ(clearance(path, b, 0.0, exact.value_m + 1.0).value_m, exact.value_m);
  EXPECT_GE(clearance(path, b, 0.0, exact.value_m - 50.0).value_m, exact.value_m - 50.0);
  // 3000 m closing at 100 m/s, 400 m apart at 30 s; the tube still grows there (5 m/s), so the minimum of
  // |dP| - r comes where the range rate 1e4 (s - 30) / d catches up with it: s - 30 = 5 d / 1e4 = 0.2 s.
  EXPECT_NEAR(exact.s, 30.2, 0.03);
}

// clearance() with PathBounds against clearance() without, on the same arguments: the same value and time, bit for
// bit, whenever the value is below the cutoff, and at or above the cutoff otherwise. Returns the comparisons made;
// `broken` counts those that fail when the bounds are made wrong on purpose (the bends and tubes taken as zero).
struct PruneCheck {
  int compared = 0;
  int broken = 0;
  int hinted = 0;         // hinted calls compared
  int hinted_broken = 0;  // of those with the wrong bounds, answers changed
};
void expectPrunedEqualsPlain(const SampledPath& own, const IntruderPrediction& b, double s_from, double cutoff,
                             PruneCheck& check, const char* what, int trial) {
  PathBounds ob;
  ob.build(own);
  const Clearance plain = clearance(own, b, s_from, cutoff);
  const Clearance pruned = clearance(own, ob, b, s_from, cutoff);
  if (plain.value_m < cutoff) {
    EXPECT_EQ(pruned.value_m, plain.value_m) << what << " trial " << trial << " s_from " << s_from << " cutoff " << cutoff;
    EXPECT_EQ(pruned.s, plain.s) << what << " trial " << trial << " s_from " << s_from << " cutoff " << cutoff;
  } else {
    EXPECT_GE(pruned.value_m, cutoff) << what << " trial " << trial << " s_from " << s_from;
  }
  ++check.compared;
  // The same with bounds that claim too much: a path of no bend and a tube of no width.
  PathBounds wrong = ob;
  wrong.bend.fill(0.0);
  IntruderPrediction thin = b;
  thin.bounds.bend.fill(0.0);
  thin.bounds.tube.fill(0.0);
  const Clearance bad = clearance(own, wrong, thin, s_from, cutoff);
  if (plain.value_m < cutoff ? (bad.value_m != plain.value_m || bad.s != plain.s) : bad.value_m < cutoff) ++check.broken;
  // With a hint of where the minimum is (clearance(..., hint_s)): at the minimum itself (the tightest upper bound), a
  // node either side and further off, anywhere, and hints that are none (NaN, negative, past the path): the same
  // bits every time.
  const double ds = own.ds(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const double hint : {plain.s, plain.s + ds, plain.s - ds, plain.s + 0.5 * ds, plain.s + 7.0 * ds, plain.s - 9.0 * ds,
                            s_from, 0.0, own.horizon(), 0.37 * own.horizon(), nan, -1.0, own.horizon() + 5.0}) {
    const Clearance hinted = clearance(own, ob, b, s_from, cutoff, hint);
    if (plain.value_m < cutoff) {
      EXPECT_EQ(hinted.value_m, plain.value_m) << what << " trial " << trial << " s_from " << s_from << " cutoff " << cutoff << " hint " << hint;
      EXPECT_EQ(hinted.s, plain.s) << what << " trial " << trial << " s_from " << s_from << " cutoff " << cutoff << " hint " << hint;
    } else {
      EXPECT_GE(hinted.value_m, cutoff) << what << " trial " << trial << " s_from " << s_from << " hint " << hint;
    }
    ++check.hinted;
    const Clearance bad_hinted = clearance(own, wrong, thin, s_from, cutoff, hint);
    if (plain.value_m < cutoff ? (bad_hinted.value_m != bad.value_m || bad_hinted.s != bad.s) : false) ++check.hinted_broken;
  }
}

// predictIntruder's node tubes of the exact fit (computed two nodes at a time where the build has the lanes, the
// last odd node alone) are tubeRadius at each node, bit for bit: raised (misfit) and the tables' deviation bounds,
// with and without sigmas and age, bounds that turn linear exactly on a node (s = t = dv / a) and between nodes, an
// axis off (a or dv 0), even and odd node counts, 1 s, 0.5 s and 0.3 s nodes.
TEST(TubeNodes, NodeTubesInPairsAreTheOneNodeFormulaBitForBit) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> pos(0.0, 1.0);
  const TubeParams strategy_tube;
  int checked = 0, odd_nodes = 0, on_the_turn = 0;
  for (const double ds : {1.0, 0.5, 0.3}) {
    for (const std::size_t nodes : {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{60}, std::size_t{61}}) {
      NodeTables tables;
      tables.build(nodes, ds, 20.0, strategy_tube);
      for (int trial = 0; trial < 40; ++trial) {
        MotionEstimate e = straightEstimate(Vec3(1000.0 * pos(rng), 0.0, 0.0), Vec3(50.0, 10.0 * pos(rng), 1.0));
        if (trial % 2 == 1) {  // the exact fit's sigmas
          e.position_sigma_m = 5.0 * pos(rng);
          e.velocity_sigma_mps = pos(rng);
          e.acceleration_sigma_mps2 = 0.3 * pos(rng);
        }
        if (trial % 3 == 1) e.age_s = 2.0 * pos(rng);
        TubeParams tube = strategy_tube;
        switch (trial % 5) {
          case 0:  // the tables'
            break;
          case 1:  // raised, linear from node 4 on (t = 8 / 2 = 4 s exactly)
            tube.horizontal_acceleration_mps2 = 2.0;
            tube.horizontal_velocity_mps = 8.0 * ds;
            tube.vertical_acceleration_mps2 = 0.5;
            tube.vertical_velocity_mps = 1.5 * ds;
            break;
          case 2:  // the vertical axis off
            tube.horizontal_acceleration_mps2 = 6.0 * pos(rng);
            tube.vertical_acceleration_mps2 = 0.0;
            break;
          case 3:  // both off: no deviation (its rate 0, not 0 / 0)
            tube.horizontal_velocity_mps = 0.0;
            tube.vertical_acceleration_mps2 = 0.0;
            break;
          default:
            tube.horizontal_acceleration_mps2 = 6.0 * pos(rng);
            tube.vertical_acceleration_mps2 = 3.0 * pos(rng);
            break;
        }
        for (std::size_t m = 0; m < kMotionModels; ++m) {
          IntruderPrediction b;
          b.path = SampledPath(nodes, ds);
          b.tube.resize(nodes);
          predictIntruder(e, static_cast<MotionModel>(m), tube, tables, nodes, b);
          for (std::size_t j = 0; j < nodes; ++j) {
            const double s = static_cast<double>(j) * ds;
            const TubeRadius r = tubeRadius(tube, e, static_cast<MotionModel>(m), s);
            ASSERT_EQ(std::bit_cast<std::uint64_t>(b.tube[j].r_m), std::bit_cast<std::uint64_t>(r.r_m))
                << "ds " << ds << " nodes " << nodes << " trial " << trial << " model " << m << " node " << j;
            ASSERT_EQ(std::bit_cast<std::uint64_t>(b.tube[j].rate_mps), std::bit_cast<std::uint64_t>(r.rate_mps))
                << "ds " << ds << " nodes " << nodes << " trial " << trial << " model " << m << " node " << j;
            ++checked;
            odd_nodes += static_cast<int>(j % 2);
            on_the_turn += static_cast<int>(trial % 5 == 1 && !(e.age_s > 0.0) && j == 4);
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 3 * 40 * 3 * (1 + 2 + 7 + 60 + 61));
  EXPECT_GT(odd_nodes, 10000);  // the pairs' second lane
  EXPECT_GT(on_the_turn, 50);   // s = t on a node
}

// Over seeded held paths (turns, climbs, speed changes, lines, lagged tails, winds, coordinates far from the origin) against every
// model of seeded estimates (the exact fit with and without sigmas and age, the filter's covariances, tubes raised
// as a misfit's), from seeded look-aheads and with cutoffs below, at and above the clearance.
TEST(Clearance, PrunedBlocksKeepTheBytes) {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  const model::FixedWingLimits limits;
  NodeTables tables;
  const TubeParams strategy_tube;
  tables.build(61, 1.0, 20.0, strategy_tube);
  PruneCheck check;
  model::FixedWingLimits lagged = limits;
  lagged.t_phi_s = 0.5;
  lagged.t_theta_s = 0.2;
  for (int trial = 0; trial < 1500; ++trial) {
    OwnshipPredictor predictor(trial % 6 == 5 ? lagged : limits, 1.0, 61, 1);  // the lag's tail near its line
    if (trial % 4 == 1) predictor.setWind(Vec3(15.0 * u(rng), 15.0 * u(rng), 0.0));
    const Vec3 origin = trial % 5 == 2 ? Vec3(3e5 * u(rng), 3e5 * u(rng), 2000.0) : Vec3::Zero();
    const double speed = 45.0 + 10.0 * u(rng);
    const OwnshipKinematics own = kinematicsOf(origin + Vec3(200.0 * u(rng), 200.0 * u(rng), 50.0 * u(rng)),
                                               velocityFrom(speed, kPi * u(rng), degToRad(3.0) * u(rng) * (trial % 2)), 0.0);
    const HoldCommand c{own.heading_rad + (trial % 3 == 0 ? 0.0 : kPi * u(rng)),
                        trial % 3 == 1 ? degToRad(15.0) * u(rng) : own.elevation_rad,
                        trial % 7 == 3 ? speed + 10.0 * u(rng) : speed};
    SampledPath path(61, 1.0);
    predictor.hold(own, c, 61, path);
    MotionEstimate e = straightEstimate(own.position_m + Vec3(4000.0 * u(rng), 4000.0 * u(rng), 300.0 * u(rng)),
                                        Vec3(70.0 * u(rng), 70.0 * u(rng), 4.0 * u(rng)));
    e.turn_rate_rad_s = degToRad(6.0) * u(rng);
    e.acceleration_mps2 = Vec3(2.0 * u(rng), 2.0 * u(rng), 0.3 * u(rng));
    e.ca_velocity_mps = e.velocity_mps;
    e.weight = {0.2 + pos(rng), pos(rng), pos(rng)};
    TubeParams tube = strategy_tube;
    switch (trial % 4) {
      case 0:
        break;
      case 1:  // the exact fit's sigmas and an age
        e.position_sigma_m = 5.0 * pos(rng);
        e.velocity_sigma_mps = pos(rng);
        e.acceleration_sigma_mps2 = 0.3 * pos(rng);
        e.age_s = 2.0 * pos(rng);
        break;
      case 2:  // a misfit's raised deviation bound
        tube.horizontal_acceleration_mps2 = 6.0 * pos(rng);
        tube.vertical_acceleration_mps2 = 3.0 * pos(rng);
        break;
      default: {  // the filter: covariances of p, v, a per axis from random factors, positive semi-definite
        e.filtered = true;
        for (auto& model : e.spread) {
          for (MotionEstimate::Spread& q : model) {
            const double a1 = 30.0 * u(rng), a2 = 3.0 * u(rng), a3 = 0.5 * u(rng), b2 = 2.0 * u(rng), b3 = 0.3 * u(rng), c3 = 0.4 * u(rng);
            // [p v a] = L z with L lower triangular: the covariance L L^T.
            q.pp = a1 * a1;
            q.pv = a1 * a2;
            q.pa = a1 * a3;
            q.vv = a2 * a2 + b2 * b2;
            q.va = a2 * a3 + b2 * b3;
            q.aa = a3 * a3 + b3 * b3 + c3 * c3;
          }
        }
        break;
      }
    }
    for (std::size_t m = 0; m < kMotionModels; ++m) {
      IntruderPrediction b;
      b.path = SampledPath(61, 1.0);
      b.tube.resize(61);
      predictIntruder(e, static_cast<MotionModel>(m), tube, tables, 61, b);
      const double exact = clearance(path, b).value_m;
      const double s_from = trial % 3 == 2 ? 60.0 * pos(rng) : (trial % 5 == 0 ? std::floor(20.0 * pos(rng)) : 0.0);
      for (const double cutoff : {std::numeric_limits<double>::infinity(), exact, exact + 1.0, exact - 50.0,
                                  exact + 500.0 * pos(rng), exact + 1e-9}) {
        expectPrunedEqualsPlain(path, b, s_from, cutoff, check, "model", trial);
      }
    }
  }
  EXPECT_EQ(check.compared, 1500 * 3 * 6);
  EXPECT_EQ(check.hinted, 1500 * 3 * 6 * 13);
  // The check has teeth: bounds claiming too little bend and tube change the answers, and with a hint (whose bound
  // prunes blocks the least so far does not) they change them further.
  EXPECT_GT(check.broken, 100);
  EXPECT_GT(check.hinted_broken, 100);
}

// Two intruders seen over `reports` seconds by `tracker`, one turning from the third report on, one accelerating along
// its track, from seeded states.
void reportTurningAndAccelerating(std::mt19937_64& rng, int reports, Tracker& tracker) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 p0(3000.0 * u(rng), 3000.0 * u(rng), 100.0 * u(rng)), v0(60.0 * u(rng), 60.0 * u(rng), 2.0 * u(rng));
  const Vec3 q0(3000.0 * u(rng), 3000.0 * u(rng), 100.0 * u(rng)), w0(60.0 * u(rng), 60.0 * u(rng), 0.0);
  const double rate = degToRad(8.0) * u(rng), accel = 1.5 * u(rng);
  for (int k = 0; k < reports; ++k) {
    // One intruder turning from the third report on, one accelerating along its track.
    const double t = k, tt = std::max(0.0, t - 2.0);
    const double h = headingOf(v0) + rate * tt, vh = std::hypot(v0.x(), v0.y());
    const Vec3 turn_p = p0 + v0 * std::min(t, 2.0) +
                        (rate != 0.0 ? Vec3(vh / rate * (std::sin(h) - std::sin(headingOf(v0))),
                                            vh / rate * (std::cos(headingOf(v0)) - std::cos(h)), v0.z() * tt)
                                     : Vec3(v0 * tt));
    const Vec3 dir = w0.norm() > 0.0 ? Vec3(w0.normalized()) : Vec3(1, 0, 0);
    std::vector<core::IntruderState> s(2);
    s[0].id = 0;
    s[0].position_m = turn_p;
    s[0].velocity_mps = Vec3(vh * std::cos(h), vh * std::sin(h), v0.z());
    s[1].id = 1;
    s[1].position_m = q0 + w0 * t + 0.5 * accel * t * t * dir;
    s[1].velocity_mps = w0 + accel * t * dir;
    tracker.update(t, s);
  }
}

// The same on the planner's own predictions (Planner::predict: the misfit's tubes rewritten from the one formula)
// of intruders seen turning, accelerating and flying straight, against the planner's held paths.
TEST(Clearance, PrunedBlocksKeepTheBytesOnThePlannersSet) {
  std::mt19937_64 rng(1818);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  PruneCheck check;
  for (int trial = 0; trial < 300; ++trial) {
    Planner planner(PlannerParams{}, TubeParams{}, model::FixedWingLimits{}, 1.0, 500.0, 2, 20.0);
    Tracker tracker(TrackerParams{}, 2);
    reportTurningAndAccelerating(rng, 1 + trial % 5, tracker);
    planner.predict(tracker.estimates());
    const OwnshipKinematics own = kinematicsOf(Vec3(100.0 * u(rng), 100.0 * u(rng), 0.0), velocityFrom(50.0, kPi * u(rng), 0.0), 0.0);
    for (int command = 0; command < 4; ++command) {
      planner.holdMargin(own, {own.heading_rad + kPi * u(rng), degToRad(10.0) * u(rng) * (command % 2), 50.0});
      const SampledPath& path = planner.scratch();
      for (const IntruderPrediction& b : planner.predictions()) {
        const double exact = clearance(path, b).value_m;
        for (const double cutoff : {std::numeric_limits<double>::infinity(), exact, exact + 1.0, exact - 50.0}) {
          expectPrunedEqualsPlain(path, b, 0.0, cutoff, check, "planner", trial);
        }
      }
    }
  }
  EXPECT_GT(check.compared, 300 * 4 * 2 * 4);
  EXPECT_GT(check.broken, 20);
}

// A held command's margin against the least plain clearance() over the planner's set, bit for bit.
::testing::AssertionResult marginIsTheLeastClearance(const Planner& planner, const OwnshipKinematics& own, const HoldCommand& c) {
  const double m = planner.holdMargin(own, c);
  double least = std::numeric_limits<double>::infinity();
  for (const IntruderPrediction& b : planner.predictions()) least = std::min(least, clearance(planner.scratch(), b).value_m);
  if (m == least - planner.alert()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "margin " << m << " against the least clearance less the alert "
                                     << least - planner.alert();
}

// margin() skips a prediction whose clearance against the last path evaluated, less how far this path lies from that
// one (its nodes' distance and velocities'), is at or above the least so far: on the nodes where both paths are on
// their producers' exact lines that distance is taken from the run's two ends (the difference of two lines is affine
// along it). Over seeded searches (held headings walked in small steps and jumps from one start, elevation and speed
// commands, ideal and lagged airframes, whose tails are near a line and not on one, with and without wind) every
// margin equals the least plain clearance over the set, bit for bit. With the run's far end left out of the distance
// (a bound too small where two lines part), or the cached path's tail read back as this path's, it fails at the first
// trial. (The lagged tails, taken as lines, would be off by centimetres: these seeds do not tell that apart, so
// margin() keeps them out by their bend.)
TEST(PlannerMargin, PredictionsSkippedByTheLastPathKeepTheBytes) {
  std::mt19937_64 rng(1919);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    model::FixedWingLimits limits;
    if (trial % 4 == 3) limits.t_phi_s = 0.5;
    Planner planner(PlannerParams{}, TubeParams{}, limits, 1.0, 500.0, 2, 20.0);
    if (trial % 3 == 2) planner.setWind(Vec3(8.0 * u(rng), 8.0 * u(rng), 0.0));
    Tracker tracker(TrackerParams{}, 2);
    reportTurningAndAccelerating(rng, 2 + trial % 4, tracker);
    planner.predict(tracker.estimates());
    const OwnshipKinematics own = kinematicsOf(Vec3(100.0 * u(rng), 100.0 * u(rng), 0.0), velocityFrom(50.0, kPi * u(rng), 0.0), 0.0);
    double heading = own.heading_rad + kPi * u(rng);
    for (int command = 0; command < 40; ++command) {
      heading += command % 10 == 9 ? kPi * u(rng) : degToRad(3.0) * u(rng);
      const HoldCommand c{heading, command % 7 == 3 ? degToRad(5.0) * u(rng) : own.elevation_rad,
                          command % 5 == 4 ? 50.0 + 10.0 * u(rng) : own.speed_mps};
      ASSERT_TRUE(marginIsTheLeastClearance(planner, own, c)) << "trial " << trial << " command " << command;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 200 * 40);
}

// The same in a crowd of straight intruders whose closest approaches lie within metres of each other, so that the
// least moves from one to another as the held heading is walked in small steps (each held path's straight tail starts
// at another node, and the cached path past its own tail's start is read back from that node and the tail's velocity).
// It fails, as the test above does, with the cached tail's nodes read as this path's (no distance counted there).
TEST(PlannerMargin, PredictionsSkippedByTheLastPathKeepTheBytesInACrowd) {
  std::mt19937_64 rng(2020);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr int kIntruders = 6;
  int compared = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Planner planner(PlannerParams{}, TubeParams{}, model::FixedWingLimits{}, 1.0, 500.0, kIntruders, 20.0);
    if (trial % 2 == 1) planner.setWind(Vec3(6.0 * u(rng), 6.0 * u(rng), 0.0));
    Tracker tracker(TrackerParams{}, kIntruders);
    // Crossing the ownship's track from the south at 20 to 40 s, 300 to 400 m ahead of where it will be.
    std::vector<core::IntruderState> s(kIntruders);
    const double t_ca = 20.0 + 20.0 * (0.5 + 0.5 * u(rng));
    for (int i = 0; i < kIntruders; ++i) {
      const double speed = 40.0 + 5.0 * u(rng);
      const Vec3 v(5.0 * u(rng), speed, 0.5 * u(rng));
      const Vec3 meet(50.0 * t_ca + 350.0 + 50.0 * u(rng) + 20.0 * i, 30.0 * u(rng), 20.0 * u(rng));
      s[static_cast<std::size_t>(i)].id = i;
      s[static_cast<std::size_t>(i)].velocity_mps = v;
      s[static_cast<std::size_t>(i)].position_m = meet - v * t_ca;
    }
    for (int k = 0; k < 3; ++k) {
      std::vector<core::IntruderState> now = s;
      for (core::IntruderState& x : now) x.position_m += x.velocity_mps * static_cast<double>(k);
      tracker.update(static_cast<double>(k), now);
    }
    planner.predict(tracker.estimates());
    const OwnshipKinematics own = kinematicsOf(Vec3(150.0, 0.0, 0.0), velocityFrom(50.0, 0.0, 0.0), 0.0);
    double heading = degToRad(30.0) * u(rng);
    for (int command = 0; command < 60; ++command) {
      heading += command % 15 == 14 ? degToRad(60.0) * u(rng) : degToRad(1.0) * u(rng);
      ASSERT_TRUE(marginIsTheLeastClearance(planner, own, {heading, 0.0, own.speed_mps}))
          << "trial " << trial << " command " << command;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 100 * 60);
}

// The slack of that distance for paths near a line and not on one (SampledPath::lineDeviation; slackOf and the cached
// path's cache_line_slack_m_ in Planner::margin). A lagged airframe's (t_phi = 1.5 s) holds from one point banked
// 0.3 degrees left and right, the headings 0.0025 degrees apart, are near their lines from node 1 on; their distance
// bulges to 23.5 cm at 4.1 s, inside the run, while the nodes before it, its two ends and the velocities there (what
// margin() measures) put them 6.5 cm apart: the slack, 15 cm for each path, covers the rest. An intruder head-on
// passes 50 m abeam there, on the side the second path moves to (its clearance drops by the bulge); another, behind
// and receding, is least at the start, which the paths share, and its clearance is walked across the first's drop in
// 81 steps. The second margin, taken with the first path cached (the cache holds whatever path came last, whatever
// its start: a decision's holds and its deferred holds share it), must be the least plain clearance every time. With
// both slack terms of the shift set to 0 (the rounding kept) 57 of the 81 margins are up to 17 cm too large; with
// either one alone set to 0, 6 or 7 of them, up to 2 cm.
TEST(PlannerMargin, PredictionsSkippedNearALineKeepTheBytes) {
  model::FixedWingLimits limits;
  limits.t_phi_s = 1.5;
  Planner planner(PlannerParams{}, TubeParams{}, limits, 1.0, 500.0, 2, 20.0);
  const double speed = 45.0;
  const OwnshipKinematics left = kinematicsOf(Vec3::Zero(), velocityFrom(speed, 0.0, 0.0), degToRad(-0.3));
  const OwnshipKinematics right = kinematicsOf(Vec3::Zero(), velocityFrom(speed, 0.0, 0.0), degToRad(0.3));
  const HoldCommand first{0.0, 0.0, speed}, second{degToRad(-0.0025), 0.0, speed};
  SampledPath p1(61, 1.0), p2(61, 1.0);
  planner.predictor().hold(left, first, 61, p1);
  planner.predictor().hold(right, second, 61, p2);
  // Both tails near a line, not on one, from the same node (the run whose two ends margin() measures).
  ASSERT_EQ(p1.lineFrom(), 1u);
  ASSERT_EQ(p2.lineFrom(), 1u);
  double slack = 0.0;  // the larger path's (slackOf)
  for (const SampledPath* p : {&p1, &p2}) {
    EXPECT_GT(p->lineDeviation(), 0.0);
    EXPECT_LT(p->lineDeviation(), 0.1);
    slack = std::max(slack, 2.0 * (p->lineDeviation() + 0.3 * p->ds() * p->lineVelocityDeviation()));
  }
  Vec3 bulge_p, bulge_v;
  p1.at(4.1, bulge_p, bulge_v);
  const Vec3 head_on(-45.0, 0.0, 0.0);
  const MotionEstimate abeam = straightEstimate(bulge_p + Vec3(0.0, 50.0, 0.0) - head_on * 4.1, head_on);
  const auto clearances = [&](double behind_m) {
    const std::vector<MotionEstimate> estimates{abeam, straightEstimate(Vec3(-behind_m, 0.0, 0.0), head_on)};
    planner.predict(estimates);
    EXPECT_EQ(planner.predictions().size(), 2u);
    std::vector<std::pair<double, double>> c;
    for (const IntruderPrediction& b : planner.predictions()) c.emplace_back(clearance(p1, b).value_m, clearance(p2, b).value_m);
    return c;
  };
  // The receding one's clearance is its distance at the start less its tube there: from a probe.
  const auto probe = clearances(100.0);
  const double tube0 = 100.0 - probe[1].first, before = probe[0].first, after = probe[0].second;
  EXPECT_EQ(probe[1].first, probe[1].second);
  // The drop is more than margin() measures plus one path's slack: the nodes up to the run's first and its last, 0.3
  // ds (kHermiteVelocityWeight) times the velocities' distance up to the run's first.
  double measured_p = (p2.position(60) - p1.position(60)).norm(), measured_v = 0.0;
  for (std::size_t k = 0; k <= 1; ++k) {
    measured_p = std::max(measured_p, (p2.position(k) - p1.position(k)).norm());
    measured_v = std::max(measured_v, (p2.velocity(k) - p1.velocity(k)).norm());
  }
  EXPECT_GT(before - after, measured_p + 0.3 * measured_v + slack + 0.01);
  for (int j = 0; j <= 80; ++j) {
    const auto c = clearances(tube0 + after + (before - after) * j / 80.0);
    ASSERT_EQ(planner.holdMargin(left, first), std::min(c[0].first, c[1].first) - planner.alert()) << "step " << j;
    EXPECT_TRUE(marginIsTheLeastClearance(planner, right, second)) << "step " << j;
  }
}

// The hint's guard: clearance(..., hint_s) calls clearance() again without its bound when a local minimum refined
// between two nodes comes at or below the bound while every node sampled before is above it (then the least it
// found is not told from what the bound let it skip). An intruder crosses the ownship's line head-on at 150 m/s
// between nodes 13 and 14, 5 to 60 m abeam, its tube growing with an acceleration sigma so that at the horizon's
// last node, the hint's, the clearance comes between the crossing's refined minimum and its nodes. The hinted
// answer must be the plain one bit for bit. (These cases give the plain answer with the guard taken out as well,
// measured: the plain loop refines the crossing's interval too and finds the same minimum. The case the guard is
// for, an interval the bounded loop refines and the plain one does not, is not among them.)
TEST(Clearance, AHintWhoseBoundACrossingBetweenNodesGoesUnderGivesThePlainAnswer) {
  const model::FixedWingLimits limits;
  NodeTables tables;
  const TubeParams tube;
  tables.build(61, 1.0, 20.0, tube);
  OwnshipPredictor predictor(limits, 1.0, 61, 1);
  const OwnshipKinematics own = kinematicsOf(Vec3::Zero(), velocityFrom(50.0, 0.0, 0.0), 0.0);
  SampledPath path(61, 1.0);
  predictor.hold(own, HoldCommand{0.0, 0.0, 50.0}, 61, path);
  PathBounds ob;
  ob.build(path);
  int compared = 0, guarded = 0;
  for (const double abeam : {5.0, 20.0, 40.0, 60.0}) {
    for (const double phase : {0.3, 0.5, 0.7}) {
      for (int i = 0; i <= 400; ++i) {
        const double t_cross = 13.0 + phase;
        MotionEstimate e = straightEstimate(Vec3(150.0 * t_cross, abeam, 0.0), Vec3(-100.0, 0.0, 0.0));
        e.acceleration_sigma_mps2 = 1.6 + 0.002 * i;
        IntruderPrediction b;
        b.path = SampledPath(61, 1.0);
        b.tube.resize(61);
        predictIntruder(e, MotionModel::kConstantVelocity, tube, tables, 61, b);
        const Clearance plain = clearance(path, b);
        const Clearance hinted = clearance(path, ob, b, 0.0, std::numeric_limits<double>::infinity(), path.horizon());
        EXPECT_EQ(hinted.value_m, plain.value_m) << "abeam " << abeam << " phase " << phase << " i " << i;
        EXPECT_EQ(hinted.s, plain.s) << "abeam " << abeam << " phase " << phase << " i " << i;
        ++compared;
        // The guard's case, told from outside: the hint's node (the last) above the answer, the nodes up to the
        // crossing all above the hint's.
        const auto node = [&](std::size_t k) { return (path.position(k) - b.path.position(k)).norm() - b.tube[k].r_m; };
        bool above = true;
        for (std::size_t k = 0; k <= 14; ++k) above = above && node(k) > node(60);
        if (above && plain.value_m < node(60) && plain.s > 13.0 && plain.s < 14.0) ++guarded;
      }
    }
  }
  EXPECT_EQ(compared, 4 * 3 * 401);
  EXPECT_GT(guarded, 30);
}

// The largest distance, over `trials` seeded states and held commands, between the predictor's held path and
// model::FixedWing with the same limits (RK4 at 10 ms) after each of 60 samples.
double worstAgainstTheFixedWingModel(const model::FixedWingLimits& limits, std::uint64_t seed, int trials) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const OwnshipPredictor predictor(limits, 1.0, 61, 1);
  double worst = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    model::FixedWingState s0;
    s0.speed_mps = 45.0 + 10.0 * u(rng);
    s0.heading_rad = kPi * u(rng);
    s0.elevation_rad = degToRad(5.0) * u(rng);
    const HoldCommand c{s0.heading_rad + kPi * u(rng), degToRad(20.0) * u(rng), s0.speed_mps + 15.0 * u(rng)};
    SampledPath path(61, 1.0);
    predictor.hold(kinematicsOf(s0.position_m, s0.velocity(), 0.0), c, 61, path);
    model::FixedWing uav(limits, 1.0, s0);
    for (int k = 1; k <= 60; ++k) {
      uav.setCommand(c.heading_rad, c.elevation_rad, c.speed_mps);
      for (int j = 0; j < 100; ++j) uav.step(0.01);
      worst = std::max(worst, (uav.state().position_m - path.position(static_cast<std::size_t>(k))).norm());
    }
  }
  return worst;
}

// The predictor flies a held command as model::FixedWing does (ideal response), sample by sample.
TEST(OwnshipPredictor, HoldMatchesTheFixedWingModel) {
  // A few centimetres after 60 s: the predictor takes the turn rate at the mid-sample speed and elevation.
  EXPECT_LT(worstAgainstTheFixedWingModel({}, 5, 300), 0.5);
}

// The lagged response's fast sample (series for small angles, the lag's exponentials and the heading's
// trigonometry computed once) flies the same path as the general model's step, sample by sample, over random
// states, banks and commands, for bank lags and elevation lags.
TEST(OwnshipPredictor, LaggedHoldMatchesTheGeneralStep) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  int checked = 0;
  for (const auto& [t_phi, t_theta] : {std::pair{0.5, 0.0}, std::pair{0.2, 0.0}, std::pair{1.5, 0.0},
                                       std::pair{0.0, 0.4}, std::pair{0.5, 0.4}}) {
    model::FixedWingLimits limits;
    limits.t_phi_s = t_phi;
    limits.t_theta_s = t_theta;
    const OwnshipPredictor predictor(limits, 1.0, 61, 1);
    for (int trial = 0; trial < 200; ++trial) {
      const Vec3 v0 = velocityFrom(45.0 + 10.0 * u(rng), kPi * u(rng), degToRad(5.0) * u(rng));
      const double bank0 = degToRad(40.0) * u(rng);
      // Small turns (the lag's oscillation about the heading: the series) and large ones.
      const double turn = trial % 2 == 0 ? degToRad(2.0) * u(rng) : kPi * u(rng);
      const HoldCommand c{headingOf(v0) + turn, degToRad(20.0) * u(rng), v0.norm() + (trial % 3 == 0 ? 15.0 * u(rng) : 0.0)};
      OwnshipKinematics s = kinematicsOf(Vec3(100.0 * u(rng), 100.0 * u(rng), 50.0 * u(rng)), v0, bank0);
      SampledPath path(61, 1.0);
      predictor.hold(s, c, 61, path);
      for (std::size_t k = 1; k <= 60; ++k) {
        s = predictor.step(s, c);
        worst = std::max(worst, (s.position_m - path.position(k)).norm());
        EXPECT_LT((s.velocity_mps - path.velocity(k)).norm(), 1e-8) << "T_phi " << t_phi << " trial " << trial << " k " << k;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 5 * 200 * 60);
  // Round-off over 60 samples, 3 km of flight.
  EXPECT_LT(worst, 1e-6);
}

// A predictor built for fewer nodes than a path has flies that path a sample at a time throughout (no prefix cache,
// no closed-form tail): the reference for the two tests below, the lagged hold as it was before either.
OwnshipPredictor steppedReference(const model::FixedWingLimits& limits, double t_sam_s, std::size_t stride) {
  return OwnshipPredictor(limits, t_sam_s, 1, stride);
}

// A lag case's predictor of `nodes` nodes beside its stepped reference, and its node spacing.
struct LaggedPredictors {
  model::FixedWingLimits limits;
  OwnshipPredictor fast, reference;
  double ds;
  LaggedPredictors(const test_holds::LaggedCase& cs, std::size_t nodes)
      : limits(test_holds::laggedLimits(cs)),
        fast(limits, cs.t_sam, nodes, cs.stride),
        reference(steppedReference(limits, cs.t_sam, cs.stride)),
        ds(cs.t_sam * static_cast<double>(cs.stride)) {}
};

// The worst distances of held paths from the same holds flown a sample at a time, and how many differ at all.
struct SteppedComparison {
  double worst_p = 0.0, worst_v = 0.0;
  double worst_across = 0.0;  // of the position, across the commanded heading
  int checked = 0, differing = 0;
  // `fast`'s held path of `h` over `nodes` nodes (into `got`) against `reference`'s, in h's wind.
  void add(OwnshipPredictor& fast, const OwnshipPredictor& reference, const test_holds::SeededHold& h, std::size_t nodes,
           SampledPath& got) {
    fast.setWind(h.wind);
    fast.hold(h.start, h.command, nodes, got);
    OwnshipPredictor windy = reference;
    windy.setWind(h.wind);
    SampledPath want(nodes, got.ds());
    windy.hold(h.start, h.command, nodes, want);
    bool differs = false;
    for (std::size_t k = 0; k < nodes; ++k) {
      const double dp = (got.position(k) - want.position(k)).norm(), dv = (got.velocity(k) - want.velocity(k)).norm();
      worst_p = std::max(worst_p, dp);
      worst_v = std::max(worst_v, dv);
      const Vec3 n(-std::sin(h.command.heading_rad), std::cos(h.command.heading_rad), 0.0);
      worst_across = std::max(worst_across, std::abs((got.position(k) - want.position(k)).dot(n)));
      differs = differs || dp > 0.0 || dv > 0.0;
      ++checked;
    }
    if (differs) ++differing;
  }
};

// `trials` seeded holds per case (test_holds::seededHold, one generator seeded with `seed` over the cases in turn), each
// flown by the fast predictor and a sample at a time, compared node by node.
SteppedComparison compareSeededHolds(std::span<const test_holds::LaggedCase> cases, std::size_t nodes, int trials,
                                     std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  SteppedComparison cmp;
  for (const test_holds::LaggedCase& cs : cases) {
    LaggedPredictors lp(cs, nodes);
    for (int trial = 0; trial < trials; ++trial) {
      SampledPath got(nodes, lp.ds);
      cmp.add(lp.fast, lp.reference, test_holds::seededHold(rng, lp.limits, cs.t_sam, trial), nodes, got);
    }
  }
  return cmp;
}

// What every stepped comparison asserts: each of `holds` holds compared at its `nodes` nodes, the tail taken (its
// round-off differs from the stepped one) in most of them, every node within `p_bound` m and `v_bound` m/s.
void expectWithin(const SteppedComparison& cmp, const char* what, int holds, std::size_t nodes, double p_bound, double v_bound) {
  EXPECT_EQ(cmp.checked, holds * static_cast<int>(nodes)) << what;
  EXPECT_GT(cmp.differing, holds / 2) << what;
  EXPECT_LT(cmp.worst_p, p_bound) << what << ": worst position " << cmp.worst_p;
  EXPECT_LT(cmp.worst_v, v_bound) << what << ": worst velocity " << cmp.worst_v;
  std::printf("%s: worst %.3g m, %.3g m/s over %d holds (%d differing)\n", what, cmp.worst_p, cmp.worst_v, holds, cmp.differing);
}

// The lagged hold's closed-form tail (the lag's linear response once the heading error and the bank are below
// kLaggedTailRad) against the same hold flown a sample at a time, over seeded states: bank and elevation lags, sample
// times and strides, speeds, banks, winds, turns large, small, near zero and none, elevation and speed changes.
TEST(OwnshipPredictor, LaggedTailMatchesTheSteppedPath) {
  // Measured: 1.6e-8 m and 9.3e-10 m/s (the terms of fourth order along the track that the tail leaves out).
  expectWithin(compareSeededHolds(test_holds::kLaggedCases, 61, 600, 31), "seeded tails", 7 * 600, 61, 1e-7, 1e-8);
}

// The tail's cubic terms (of the bank command's atan, the half-samples' tan and the arcs' sines) and the shifted start
// that carries them past its first rows: holds that begin in the tail (steady, their heading error and bank just inside
// kLaggedTailRad, where the cubic terms are largest) lie within 3e-8 m and 2e-9 m/s of the same holds flown a sample
// at a time, at every node, over the seeded cases' lags, sample times and strides, speeds, headings and winds. The
// linear response alone misses them by about a micrometre.
TEST(OwnshipPredictor, LaggedTailCubicTermsMatchTheSteppedPath) {
  std::mt19937_64 rng(91);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SteppedComparison cmp;
  int from_the_start = 0;
  for (const test_holds::LaggedCase& cs : test_holds::kLaggedCases) {
    const std::size_t nodes = 61;
    LaggedPredictors lp(cs, nodes);
    const model::FixedWingLimits& limits = lp.limits;
    for (int trial = 0; trial < 300; ++trial) {
      const double speed = limits.speed_min_mps + (limits.speed_max_mps - limits.speed_min_mps) * 0.5 * (u(rng) + 1.0);
      const Vec3 v0 = velocityFrom(speed, kPi * u(rng), degToRad(5.0) * u(rng));
      const double q = std::hypot(v0.x(), v0.y()) / (kGravity * cs.t_sam);
      // Each within 0.6-0.99 of the hand-over, either sign.
      auto near = [&](double most) { return most * (0.6 + 0.39 * std::abs(u(rng))) * (u(rng) < 0.0 ? -1.0 : 1.0); };
      const double r0 = near(OwnshipPredictor::kLaggedTailRad / std::max(1.0, q));
      const double bank0 = near(OwnshipPredictor::kLaggedTailRad / std::max(1.0, 1.0 / q));
      const test_holds::SeededHold h{kinematicsOf(Vec3(1000.0 * u(rng), 1000.0 * u(rng), 50.0 * u(rng)), v0, bank0),
                                     HoldCommand{headingOf(v0) + r0, elevationOf(v0), v0.norm()},
                                     trial % 2 == 0 ? Vec3(15.0 * u(rng), 15.0 * u(rng), 0.0) : Vec3(Vec3::Zero())};
      SampledPath got(nodes, lp.ds);
      cmp.add(lp.fast, lp.reference, h, nodes, got);
      from_the_start += got.lineFrom() == 1 ? 1 : 0;  // the tail from the start's sample on: its line from node 1
    }
  }
  EXPECT_EQ(cmp.checked, 7 * 300 * 61);
  EXPECT_EQ(from_the_start, 7 * 300);  // every hold was the tail throughout
  // Measured: 1.4e-8 m and 9.7e-10 m/s (the terms of fourth order along the track that the tail leaves out, and the
  // cubic forcing after its cubic rows).
  EXPECT_LT(cmp.worst_p, 3e-8) << "worst position " << cmp.worst_p;
  EXPECT_LT(cmp.worst_v, 2e-9) << "worst velocity " << cmp.worst_v;
  EXPECT_LT(cmp.worst_across, 5e-9) << "worst across " << cmp.worst_across;
  std::printf("tails from the start: worst %.3g m (%.3g m across), %.3g m/s over %d holds\n", cmp.worst_p,
              cmp.worst_across, cmp.worst_v, 7 * 300);
}

// The tail's table pairs row k with row k + stride (two nodes a stride apart per lane pair, the last node alone when
// their count is odd): at odd strides (3, 5, which the seeded cases do not have) and for paths of fewer nodes than
// the predictor was built for, of either parity, every node lies within the tail's bounds of the path flown a sample
// at a time, and a shorter path's nodes are the longer one's, bit for bit.
TEST(OwnshipPredictor, LaggedTailPairsHoldAtOddStridesAndShorterPaths) {
  std::mt19937_64 rng(53);
  SteppedComparison cmp;
  const test_holds::LaggedCase cases[] = {{0.5, 0.0, 0.5, 3}, {0.5, 0.3, 0.2, 5}, {1.0, 0.0, 1.0, 3}};
  for (const test_holds::LaggedCase& cs : cases) {
    const std::size_t built = 61;
    LaggedPredictors lp(cs, built);
    const model::FixedWingLimits& limits = lp.limits;
    OwnshipPredictor& fast = lp.fast;
    const double ds = lp.ds;
    for (int trial = 0; trial < 300; ++trial) {
      const test_holds::SeededHold h = test_holds::seededHold(rng, limits, cs.t_sam, trial);
      SampledPath full(built, ds);
      cmp.add(fast, lp.reference, h, built, full);
      for (const std::size_t nodes : {std::size_t{40}, std::size_t{41}}) {
        SampledPath got(built, ds);
        fast.hold(h.start, h.command, nodes, got);
        for (std::size_t k = 0; k < nodes; ++k) {
          EXPECT_EQ(got.position(k), full.position(k)) << "trial " << trial << " nodes " << nodes << " node " << k;
          EXPECT_EQ(got.velocity(k), full.velocity(k)) << "trial " << trial << " nodes " << nodes << " node " << k;
        }
      }
    }
  }
  expectWithin(cmp, "odd strides", 3 * 300, 61, 1e-7, 1e-8);
}

// Long samples (t_sam 2 to 5 s, as long as V_h / g and longer, so that q = V_h / (g t_sam) is 2 or less): the tail's
// heading error at the hand-over is then kLaggedTailRad / max(2, q), where the terms it leaves out along the track
// (r^4 / 24, fourth order) would grow with the heading error itself. Seeded holds, as the tests above, within 1e-7 m
// and 1e-8 m/s of the path flown a sample at a time.
TEST(OwnshipPredictor, LaggedTailAtLongSamplesMatchesTheSteppedPath) {
  const test_holds::LaggedCase cases[] = {{0.5, 0.0, 2.0, 1}, {1.5, 0.0, 4.0, 1}, {1.0, 0.0, 5.0, 1}};
  expectWithin(compareSeededHolds(cases, 31, 600, 101), "long samples", 3 * 600, 31, 1e-7, 1e-8);
}

// How near the tail is to one line (SampledPath::setLineDeviation), which Planner::margin's distances between paths
// rest on: every node of the tail lies within the deviation it states of the line the tail closes on, and every
// velocity within its velocity deviation of that line's. That line is read off the same hold flown by a predictor of
// 400 more nodes: its last node and velocity, where the tail has closed on it to round-off. Over the seeded lags,
// sample times, strides, speeds, turns and winds, the bounds must hold to the round-off of the nodes' magnitudes; the
// largest departures come within a factor of two of them (measured: 0.997 and 1.000 of them), so that a bound half as
// large fails.
TEST(OwnshipPredictor, LaggedTailLiesWithinItsDeviationOfOneLine) {
  std::mt19937_64 rng(97);
  int near_lines = 0, checked = 0;
  double worst_p = 0.0, worst_v = 0.0;  // departures over the bounds, where the bounds are above the round-off
  for (const test_holds::LaggedCase& cs : test_holds::kLaggedCases) {
    const std::size_t nodes = 61, longer = nodes + 400;
    const model::FixedWingLimits limits = test_holds::laggedLimits(cs);
    const double ds = cs.t_sam * static_cast<double>(cs.stride);
    OwnshipPredictor fast(limits, cs.t_sam, nodes, cs.stride), far(limits, cs.t_sam, longer, cs.stride);
    for (int trial = 0; trial < 600; ++trial) {
      const test_holds::SeededHold h = test_holds::seededHold(rng, limits, cs.t_sam, trial);
      fast.setWind(h.wind);
      far.setWind(h.wind);
      SampledPath got(nodes, ds), line(longer, ds);
      fast.hold(h.start, h.command, nodes, got);
      far.hold(h.start, h.command, longer, line);
      if (got.lineFrom() >= nodes) continue;
      ++near_lines;
      ASSERT_LT(line.lineFrom(), longer);
      const Vec3 end = line.position(longer - 1), v = line.velocity(longer - 1);
      const double rounding = 1e-13 * (got.lineMagnitude() + line.lineMagnitude());
      const double e_p = got.lineDeviation(), e_v = got.lineVelocityDeviation();
      for (std::size_t k = got.lineFrom(); k < nodes; ++k) {
        const double dp = (got.position(k) - (end + v * (static_cast<double>(k) - static_cast<double>(longer - 1)) * ds)).norm();
        const double dv = (got.velocity(k) - v).norm();
        ASSERT_LE(dp, e_p + rounding) << "case t_phi " << cs.t_phi << " trial " << trial << " node " << k;
        ASSERT_LE(dv, e_v + rounding) << "case t_phi " << cs.t_phi << " trial " << trial << " node " << k;
        if (e_p > 1e3 * rounding) worst_p = std::max(worst_p, dp / e_p);
        if (e_v > 1e3 * rounding) worst_v = std::max(worst_v, dv / e_v);
        ++checked;
      }
    }
  }
  EXPECT_GT(near_lines, 7 * 600 / 4);
  EXPECT_GT(checked, 7 * 600 * 5);
  EXPECT_GT(worst_p, 0.5);  // the bounds are not loose by more than a factor 2
  EXPECT_GT(worst_v, 0.5);
  std::printf("tails near a line: %d holds, %d nodes, worst departures %.3g and %.3g of their bounds\n", near_lines, checked,
              worst_p, worst_v);
}

// `warm`'s held path of `c` from `s` (into `got`) against that of a predictor that has flown nothing: the same nodes
// and marks, bit for bit.
void expectHoldFliesAsCold(const OwnshipPredictor& warm, const model::FixedWingLimits& limits, const OwnshipKinematics& s,
                           const HoldCommand& c, SampledPath& got, int start, int n) {
  SampledPath want(61, 1.0);
  warm.hold(s, c, 61, got);
  OwnshipPredictor cold(limits, 1.0, 61, 1);
  cold.setWind(warm.wind());
  cold.hold(s, c, 61, want);
  for (std::size_t k = 0; k < 61; ++k) {
    ASSERT_EQ(got.position(k), want.position(k)) << "start " << start << " command " << n << " node " << k;
    ASSERT_EQ(got.velocity(k), want.velocity(k)) << "start " << start << " command " << n << " node " << k;
  }
  ASSERT_EQ(got.lineFrom(), want.lineFrom()) << "start " << start << " command " << n;
  ASSERT_EQ(got.lineMagnitude(), want.lineMagnitude()) << "start " << start << " command " << n;
  ASSERT_EQ(got.helixFrom(), want.helixFrom()) << "start " << start << " command " << n;
  ASSERT_EQ(got.helixTo(), want.helixTo()) << "start " << start << " command " << n;
}

// The turn at the rate limit is flown once per start, elevation, speed and side, and replayed for every held
// heading beyond it: bit for bit the path a fresh predictor flies, whatever the order of the commands.
// A search's sequence of holds from each of 100 seeded starts (headings either way, small and large, some repeated,
// elevations and speeds interleaved), flown by one predictor throughout (its caches warm) and by a fresh one each
// time: ASSERTs the same bytes, and calls check(path, turn) on each path the warm one flew. With `ideal`, level
// starts every other time, no bank, and a seeded wind every third start.
template <class Check>
void expectWarmFliesAsCold(const model::FixedWingLimits& limits, std::uint64_t seed, bool ideal, Check&& check) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  OwnshipPredictor warm(limits, 1.0, 61, 1);
  for (int start = 0; start < 100; ++start) {
    const Vec3 v0 = velocityFrom(45.0 + 10.0 * u(rng), kPi * u(rng), degToRad(3.0) * u(rng) * (ideal ? start % 2 : 1));
    const OwnshipKinematics s =
        kinematicsOf(Vec3(100.0 * u(rng), 100.0 * u(rng), 0.0), v0, ideal ? 0.0 : degToRad(30.0) * u(rng));
    warm.setWind(ideal && start % 3 == 1 ? Vec3(10.0 * u(rng), 10.0 * u(rng), 0.0) : Vec3(Vec3::Zero()));
    for (int n = 0; n < 40; ++n) {
      const double turn = n % 7 == 0 ? 0.0 : kPi * u(rng);
      const HoldCommand c{headingOf(v0) + turn, n % 5 == 0 ? degToRad(10.0) * u(rng) : elevationOf(v0),
                          n % 9 == 0 ? v0.norm() + 5.0 : v0.norm()};
      SampledPath got(61, 1.0);
      expectHoldFliesAsCold(warm, limits, s, c, got, start, n);
      check(got, turn);
    }
  }
}

TEST(OwnshipPredictor, LaggedPrefixCacheKeepsTheBytes) {
  model::FixedWingLimits limits;
  limits.t_phi_s = 0.5;
  limits.t_theta_s = 0.2;
  int checked = 0, replayed = 0, tails = 0;
  expectWarmFliesAsCold(limits, 32, false, [&](const SampledPath& got, double turn) {
    ++checked;
    if (std::abs(turn) > 2.0 * limits.turn_rate_max_rad_s) ++replayed;
    // The tail in closed form is marked near a line: its bends within the bound it states.
    for (std::size_t k = got.lineFrom(); k < 60; ++k) {
      const Vec3 d = 6.0 * (got.position(k + 1) - got.position(k)), v0 = got.velocity(k), v1 = got.velocity(k + 1);
      const double bound = got.lineBend() + 1e-13 * got.lineMagnitude();
      ASSERT_LE((d - 4.0 * v0 - 2.0 * v1).norm(), bound) << "node " << k;
      ASSERT_LE((2.0 * v0 + 4.0 * v1 - d).norm(), bound) << "node " << k;
    }
    tails += got.lineFrom() < 60 ? 1 : 0;
  });
  EXPECT_EQ(checked, 4000);
  EXPECT_GT(replayed, 2000);
  EXPECT_GT(tails, 1000);
}

// The ideal response's turn at the full rate is kept per start and side and replayed (ideal_prefix_): the same
// bytes as a predictor that has flown nothing before, and the line after the turn marked as the producer computed
// it (SampledPath::setLine): one velocity, each node one velocity's step from the last to round-off.
TEST(OwnshipPredictor, IdealPrefixCacheKeepsTheBytes) {
  const model::FixedWingLimits limits;
  int checked = 0, lines = 0;
  expectWarmFliesAsCold(limits, 33, true, [&](const SampledPath& got, double) {
    for (std::size_t k = got.lineFrom(); k < 60; ++k) {
      ASSERT_EQ(got.velocity(k + 1), got.velocity(k)) << "node " << k;
      ASSERT_LE((got.position(k + 1) - got.position(k) - got.velocity(k)).cwiseAbs().maxCoeff(), 1e-14 * got.lineMagnitude());
    }
    lines += got.lineFrom() < 60 ? 1 : 0;
    ++checked;
  });
  EXPECT_EQ(checked, 4000);
  EXPECT_GT(lines, 3000);
}

// While the elevation or the speed still moves, the samples turning at the rate limit one way are kept per start, side
// and elevation and speed commands (moving_prefix_), and so is the full-rate turn that follows them (ideal_prefix_
// from the sample the commands are reached at): a predictor that has flown the heading searches of many starts flies
// every held path as one that has flown nothing, bit for bit. The commands share each start's elevation and speed
// (as a heading search does) or change them (as the elevation and speed searches do), with headings near the
// current one (turns below the limit), far on either side, and across the opposite heading.
TEST(OwnshipPredictor, IdealMovingPrefixCacheKeepsTheBytes) {
  // The default airframe, and one slow to change speed, whose speed changes last longer than the samples kept.
  model::FixedWingLimits slow_limits;
  slow_limits.acceleration_max_mps2 = 0.5;
  const model::FixedWingLimits default_limits;
  std::mt19937_64 rng(34);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  OwnshipPredictor warm_default(default_limits, 1.0, 61, 1), warm_slow(slow_limits, 1.0, 61, 1);
  int checked = 0, moving = 0;
  for (int start = 0; start < 200; ++start) {
    const model::FixedWingLimits& limits = start % 2 == 0 ? default_limits : slow_limits;
    OwnshipPredictor& warm = start % 2 == 0 ? warm_default : warm_slow;
    const Vec3 v0 = velocityFrom(45.0 + 10.0 * u(rng), kPi * u(rng), degToRad(5.0) * u(rng));
    const OwnshipKinematics s = kinematicsOf(Vec3(100.0 * u(rng), 100.0 * u(rng), 0.0), v0, 0.0);
    warm.setWind(start % 4 == 1 ? Vec3(10.0 * u(rng), 10.0 * u(rng), 0.0) : Vec3(Vec3::Zero()));
    double theta_c = start % 3 == 0 ? elevationOf(v0) : degToRad(15.0) * u(rng);
    double speed_c = start % 3 == 1 ? v0.norm() : v0.norm() + 8.0 * u(rng);
    for (int n = 0; n < 30; ++n) {
      if (n % 10 == 9) {  // another elevation or speed command from the same start, some longer than the samples kept
        theta_c = degToRad(15.0) * u(rng);
        speed_c = v0.norm() + (n == 19 ? 30.0 : 8.0) * u(rng);
      }
      const double turn = n % 6 == 0 ? degToRad(3.0) * u(rng) : (n % 6 == 1 ? kPi : kPi * u(rng));
      const HoldCommand c{headingOf(v0) + turn, theta_c, speed_c};
      SampledPath got(61, 1.0);
      expectHoldFliesAsCold(warm, limits, s, c, got, start, n);
      moving += theta_c != elevationOf(v0) || speed_c != v0.norm() ? 1 : 0;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6000);
  EXPECT_GT(moving, 4000);
}

// What a helix mark (SampledPath::setHelix) promises: on every interval it marks, both end terms of PathBounds::build
// (V = ds v) within the bound it states; and the bounds built with it at or above those built by measuring every
// interval (the mark dropped: it is, on return). Counts the intervals checked.
void checkHelixMark(SampledPath& path, const std::string& where, int& intervals) {
  const double bound = path.helixBend() + 1e-13 * path.helixMagnitude();
  const double ds = path.ds();
  for (std::size_t j = path.helixFrom(); j < path.helixTo(); ++j) {
    const Vec3 d = 6.0 * (path.position(j + 1) - path.position(j)), w0 = ds * path.velocity(j), w1 = ds * path.velocity(j + 1);
    ASSERT_LE((d - 4.0 * w0 - 2.0 * w1).norm(), bound) << where << " interval " << j;
    ASSERT_LE((2.0 * w0 + 4.0 * w1 - d).norm(), bound) << where << " interval " << j;
    ++intervals;
  }
  PathBounds with, without;
  with.build(path);
  path.setHelix(0, 0, 0.0, 0.0);
  without.build(path);
  for (std::size_t b = 0; b < with.blocks; ++b) ASSERT_GE(with.bend[b], without.bend[b]) << where << " block " << b;
}

// The held path's turn at the full rate is marked as a helix (SampledPath::setHelix): on every interval it marks, both
// end terms of PathBounds::build within the bound it states; and the bounds built with it at or above those built
// by measuring every interval (the mark dropped). Starts with the elevation or speed still moving, winds, coordinates
// 3e5 m out.
TEST(OwnshipPredictor, HeldTurnsHelixBendBoundsTheirIntervals) {
  const model::FixedWingLimits limits;
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  OwnshipPredictor predictor(limits, 1.0, 61, 1);
  int marked = 0, intervals = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    predictor.setWind(trial % 3 == 1 ? Vec3(15.0 * u(rng), 15.0 * u(rng), 0.0) : Vec3(Vec3::Zero()));
    const Vec3 origin = trial % 5 == 2 ? Vec3(3e5 * u(rng), 3e5 * u(rng), 2000.0) : Vec3::Zero();
    const Vec3 v0 = velocityFrom(45.0 + 10.0 * u(rng), kPi * u(rng), degToRad(5.0) * u(rng) * (trial % 2));
    const OwnshipKinematics s = kinematicsOf(origin + Vec3(100.0 * u(rng), 100.0 * u(rng), 0.0), v0, 0.0);
    const HoldCommand c{headingOf(v0) + kPi * u(rng), trial % 4 == 0 ? degToRad(15.0) * u(rng) : elevationOf(v0),
                        trial % 6 == 0 ? v0.norm() + 8.0 * u(rng) : v0.norm()};
    SampledPath path(61, 1.0);
    predictor.hold(s, c, 61, path);
    if (path.helixFrom() >= path.helixTo()) continue;
    ++marked;
    ASSERT_NO_FATAL_FAILURE(checkHelixMark(path, "trial " + std::to_string(trial), intervals));
  }
  EXPECT_GT(marked, 2000);
  EXPECT_GT(intervals, 10000);
}

// A tracked path's rest on a closed-form plan (core::sampleHelix's nodes from the node it converged at) is marked as a
// helix: on every interval it marks, both end terms of PathBounds::build (V = ds v) within the bound it states, and
// the bounds built with it at or above those built by measuring every interval (the mark dropped). Plans that turn
// and climb, 3e5 m out, strides 1, 2, 4 and 3, ideal and lagged responses. A route (its corners) is not marked.
TEST(OwnshipPredictor, TrackedPlansHelixBendBoundsTheirIntervals) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int marked = 0, intervals = 0, routes = 0;
  // (The last: a step of 3 x 0.1 s, 0.30000000000000004, on nodes 0.3 s apart, as the planner's may be.)
  struct Spacing {
    double t_sam;
    std::size_t stride;
    double ds;
  };
  for (const Spacing sp : {Spacing{1.0, 1, 1.0}, Spacing{0.5, 2, 1.0}, Spacing{0.25, 4, 1.0}, Spacing{0.1, 3, 0.3}}) {
    for (const double t_phi : {0.0, 0.5}) {
      model::FixedWingLimits limits;
      limits.t_phi_s = t_phi;
      const std::size_t stride = sp.stride;
      const double ds = sp.ds;
      const OwnshipPredictor predictor(limits, sp.t_sam, 61, stride);
      for (int trial = 0; trial < 150; ++trial) {
        const Vec3 origin = trial % 3 == 1 ? Vec3(3e5 * u(rng), 3e5 * u(rng), 2000.0) : Vec3(Vec3::Zero());
        const Vec3 v_plan = velocityFrom(45.0 + 10.0 * u(rng), kPi * u(rng), degToRad(4.0) * u(rng) * (trial % 2));
        const bool route = trial % 10 == 9;
        const core::PlannedPath plan =
            route ? core::PlannedPath::route(origin, {origin + 20.0 * v_plan, origin + 20.0 * v_plan + Vec3(0.0, 0.0, 300.0) +
                                                                                   20.0 * core::turnedHorizontally(v_plan, 1.5)},
                                             v_plan.norm())
                  : core::PlannedPath(origin, v_plan, trial % 4 == 0 ? 0.0 : degToRad(5.0) * u(rng));
        const core::PlanSample at = plan.at(0.0);
        const OwnshipKinematics s = kinematicsOf(at.position_m + Vec3(80.0 * u(rng), 80.0 * u(rng), 10.0 * u(rng)),
                                                 velocityFrom(at.velocity_mps.norm(), at.heading_rad + 0.3 * u(rng), 0.0), 0.0);
        SampledPath path(61, ds);
        predictor.track(s, plan, 0.0, 2.5, 61, path);
        if (route) {  // (and were it marked, its corners would break the bound below)
          ++routes;
          EXPECT_GE(path.helixFrom(), path.helixTo()) << "stride " << stride << " trial " << trial;
        }
        if (path.helixFrom() >= path.helixTo()) continue;
        ++marked;
        ASSERT_NO_FATAL_FAILURE(
            checkHelixMark(path, "stride " + std::to_string(stride) + " trial " + std::to_string(trial), intervals));
      }
    }
  }
  EXPECT_GT(marked, 800);
  EXPECT_GT(intervals, 800 * 30);
  EXPECT_EQ(routes, 120);
  std::printf("tracked rests marked: %d paths, %d intervals\n", marked, intervals);
}

// The lagged predictor against model::FixedWing with the same lags (RK4 at 10 ms).
TEST(OwnshipPredictor, LaggedHoldMatchesTheFixedWingModel) {
  model::FixedWingLimits limits;
  limits.t_phi_s = 0.5;
  limits.t_theta_s = 0.3;
  // 2.5 m after 60 s with T_phi = 0.5 s: the predictor takes each half-sample's bank at its mid-point (the lag's
  // exact exponential there), the model integrates it; well inside the tubes of tens of metres it is tested against.
  EXPECT_LT(worstAgainstTheFixedWingModel(limits, 6, 100), 3.0);
}

// The lagged tracking law's path: the general step flown under the same law, until the predictor hands over to
// the plan (within kOnPlanM of it, as the ideal response does).
TEST(OwnshipPredictor, LaggedTrackMatchesTheGeneralStep) {
  model::FixedWingLimits limits;
  limits.t_phi_s = 0.5;
  const OwnshipPredictor predictor(limits, 1.0, 61, 1);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const core::PlannedPath plan(Vec3::Zero(), velocityFrom(50.0, 0.0, degToRad(3.0) * u(rng)), degToRad(2.0) * u(rng));
    const core::PlanSample at = plan.at(0.0);
    OwnshipKinematics s = kinematicsOf(at.position_m + Vec3(0.0, 400.0 * u(rng), 50.0 * u(rng)),
                                       velocityFrom(50.0, 0.5 * u(rng), 0.0), degToRad(20.0) * u(rng));
    SampledPath path(61, 1.0);
    predictor.track(s, plan, 0.0, 2.5, 61, path);
    double tau = 0.0;
    core::PlanSample at_tau = at;
    for (std::size_t k = 1; k <= 60; ++k) {
      const TrackingCommand cmd = trackingCommand(plan, s.position_m, tau, at_tau, 1.0, 2.5);
      tau = cmd.plan_t_s + 1.0;
      at_tau = cmd.ahead;
      s = predictor.step(s, {headingOf(cmd.velocity_mps), elevationOf(cmd.velocity_mps), plan.speed()});
      worst = std::max(worst, (s.position_m - path.position(k)).norm());
    }
  }
  EXPECT_LT(worst, 1.0);
}

// In a wind the predictor's held path is the air-mass path carried by the wind: against model::FixedWing flown in
// the same constant wind (RK4 at 10 ms), from its ground position with its air velocity, ideal and lagged.
TEST(OwnshipPredictor, HoldInAWindMatchesTheFixedWingModel) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const double t_phi : {0.0, 0.5}) {
    model::FixedWingLimits limits;
    limits.t_phi_s = t_phi;
    OwnshipPredictor predictor(limits, 1.0, 61, 1);
    double worst = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
      const Vec3 wind(15.0 * u(rng), 15.0 * u(rng), 0.0);
      predictor.setWind(wind);
      const model::WindField field(wind, 0.1, {});
      model::FixedWingState s0;
      s0.speed_mps = 45.0 + 10.0 * u(rng);
      s0.heading_rad = kPi * u(rng);
      const HoldCommand c{s0.heading_rad + kPi * u(rng), 0.0, s0.speed_mps};
      SampledPath path(61, 1.0);
      predictor.hold(kinematicsOf(s0.position_m, s0.velocity(), 0.0), c, 61, path);
      model::FixedWing uav(limits, 1.0, s0);
      uav.setWind(&field, 0.0);
      EXPECT_LT((path.velocity(0) - uav.groundVelocity()).norm(), 1e-12);
      for (int k = 1; k <= 60; ++k) {
        uav.setCommand(c.heading_rad, c.elevation_rad, c.speed_mps);
        for (int j = 0; j < 100; ++j) uav.step(0.01);
        worst = std::max(worst, (uav.state().position_m - path.position(static_cast<std::size_t>(k))).norm());
      }
    }
    // The still-air bounds of the two tests above: the wind adds nothing but its exact drift.
    EXPECT_LT(worst, t_phi > 0.0 ? 3.0 : 0.5) << "T_phi " << t_phi;
  }
}

// The wind triangle: the air velocity has the airspeed and, with the wind, lies along the ground velocity asked for,
// over random tracks and winds weaker across than the airspeed; a crosswind stronger than the airspeed is met head on.
TEST(AirCommand, HoldsTheTrackAtTheAirspeed) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const Vec3 ground = velocityFrom(30.0 + 40.0 * (u(rng) + 1.0), kPi * u(rng), degToRad(10.0) * u(rng));
    const Vec3 wind(20.0 * u(rng), 20.0 * u(rng), 2.0 * u(rng));
    const double v = 45.0 + 10.0 * u(rng);
    const Vec3 air = airCommand(ground, wind, v);
    EXPECT_NEAR(air.norm(), v, 1e-9);
    const Vec3 d = ground.normalized();
    const Vec3 over = air + wind;
    EXPECT_LT((over - over.dot(d) * d).norm(), 1e-9) << trial;
    EXPECT_GT(over.dot(d), 0.0);
    ++checked;
  }
  EXPECT_EQ(checked, 5000);
  const Vec3 air = airCommand(Vec3(50, 0, 0), Vec3(0, 60, 0), 50.0);
  EXPECT_NEAR((air - Vec3(0, -50, 0)).norm(), 0.0, 1e-12);
}

TEST(OwnshipPredictor, HoldOfTheCurrentHeadingIsAStraightLine) {
  const OwnshipPredictor predictor({}, 1.0, 61, 1);
  SampledPath path(61, 1.0);
  const Vec3 v = velocityFrom(50.0, 0.3, 0.05);
  predictor.hold(kinematicsOf(Vec3(1, 2, 3), v, 0.0), {0.3, 0.05, 50.0}, 61, path);
  for (std::size_t k = 0; k < 61; ++k) {
    EXPECT_LT((path.position(k) - (Vec3(1, 2, 3) + v * static_cast<double>(k))).norm(), 1e-9);
  }
}

// The tracking law's command is the plan's own: one abeam step from the guess, then PlannedPath::returnVelocity at
// that plan time (at() there and a sample ahead), bit for bit, on lines (of heading 0 too), helices, routes and a
// recorded path, from points off the plan and guesses off the abeam time.
TEST(TrackingCommand, IsThePlansReturnVelocityBitForBit) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  std::vector<TimedState> records;
  for (int k = 0; k <= 120; ++k) {
    const double t = k, h = 0.3 + 0.02 * t;
    records.push_back({t, Vec3(800.0 * std::sin(h), -800.0 * std::cos(h), 2.0 * t), Vec3(16.0 * std::cos(h), 16.0 * std::sin(h), 2.0)});
  }
  std::vector<core::PlannedPath> plans = {core::PlannedPath(Vec3(10, 20, 30), Vec3(50, 0, 0), 0.0),
                                          core::PlannedPath(Vec3(10, 20, 30), velocityFrom(50.0, 1.1, 0.02), 0.0),
                                          core::PlannedPath(Vec3(3e5, -2e5, 1000), velocityFrom(45.0, -2.0, -0.03), degToRad(3.0)),
                                          core::PlannedPath::route(Vec3::Zero(), {Vec3(1500, 0, 0), Vec3(1500, 1500, 100)}, 50.0),
                                          core::PlannedPath(records)};
  int checked = 0;
  for (const core::PlannedPath& plan : plans) {
    for (int trial = 0; trial < 200; ++trial) {
      const double t = 60.0 * pos(rng), guess = t + 2.0 * u(rng), t_sam = trial % 2 == 0 ? 1.0 : 0.5;
      const Vec3 p = plan.at(t).position_m + Vec3(300.0 * u(rng), 300.0 * u(rng), 30.0 * u(rng));
      const TrackingCommand c = trackingCommand(plan, p, guess, t_sam, 2.5);
      EXPECT_EQ(c.plan_t_s, guess - core::PlannedPath::abeamStep(plan.at(guess), p));
      const core::PlanSample ahead = plan.at(c.plan_t_s + t_sam);
      EXPECT_EQ(c.ahead.position_m, ahead.position_m);
      EXPECT_EQ(c.ahead.velocity_mps, ahead.velocity_mps);
      EXPECT_EQ(c.velocity_mps, plan.returnVelocity(c.plan_t_s, t_sam, p, 1.0 / 2.5)) << "trial " << trial;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 5 * 200);
}

// The plan-tracking law's path converges onto the plan and then is the plan.
TEST(OwnshipPredictor, TrackConvergesOntoThePlan) {
  const core::PlannedPath plan(Vec3::Zero(), Vec3(50, 0, 0), degToRad(2.0));
  const OwnshipPredictor predictor({}, 1.0, 61, 1);
  SampledPath path(61, 1.0);
  const core::PlanSample at = plan.at(0.0);
  predictor.track(kinematicsOf(at.position_m + Vec3(0, 400, 0), at.velocity_mps, 0.0), plan, 0.0, 2.5, 61, path);
  EXPECT_GT((path.position(1) - plan.at(1.0).position_m).norm(), 300.0);
  // On the path after a minute (the law re-times the plan to the point abeam, so the ownship lags its timing).
  const TrackingCommand abeam = trackingCommand(plan, path.position(60), 55.0, 1.0, 2.5);
  const TrackingCommand again = trackingCommand(plan, path.position(60), abeam.plan_t_s, 1.0, 2.5);
  EXPECT_LT((path.position(60) - plan.at(again.plan_t_s).position_m).norm(), 1.0);
  EXPECT_LT(again.plan_t_s, 59.0);
}

}  // namespace
}  // namespace deconflict::robust

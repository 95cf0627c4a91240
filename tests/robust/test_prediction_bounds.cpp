// The bounds clearance() prunes with, where predictIntruder makes them without reading every node (the CT helix's
// bend from its first interval, the CA path's from NodeTables::ca_bend), and the node tubes the planner's set shares
// between an intruder's models: each against what it stands for, computed plainly, over seeded estimates.
#include <deconflict/core/plan.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/robust/planner.hpp>
#include <deconflict/robust/prediction.hpp>
#include <deconflict/robust/tracker.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <utility>
#include <vector>

namespace deconflict::robust {
namespace {

// PathBounds::build of the path with what its producer said of it forgotten (SampledPath::resize): the bend of every
// interval computed from its nodes.
PathBounds plainBounds(const SampledPath& p) {
  SampledPath plain = p;
  plain.resize(p.nodes());
  PathBounds b;
  b.build(plain);
  return b;
}

// Over seeded CT and CA estimates (turn rates from none through 1e-9 rad/s to 30 deg/s, accelerations from none to
// 20 m/s^2, climbs, speeds to 300 m/s, coordinates to 3e5 m out, horizons and node spacings of the planner's range),
// the bend predictIntruder gives each block is at least the plain one (so it bounds the Hermite curve's P'') and
// within a micrometre and a part in 1e9 of it (so it prunes as much). Fails if either closed form drops a term.
TEST(PredictionBounds, ClosedFormBendsBoundThePlainOnes) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  int compared = 0, turning = 0, accelerating = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double ds = trial % 5 == 4 ? 2.0 : (trial % 7 == 6 ? 0.5 : 1.0);
    const std::size_t nodes = trial % 3 == 0 ? 61 : static_cast<std::size_t>(2 + (trial * 37) % 400);
    NodeTables tables;
    tables.build(nodes, ds, trial % 2 == 0 ? 20.0 : 5.0 + 60.0 * pos(rng), TubeParams{});
    MotionEstimate e;
    const Vec3 far = trial % 4 == 1 ? Vec3(3e5 * u(rng), 3e5 * u(rng), 3000.0) : Vec3::Zero();
    e.position_m = far + Vec3(5000.0 * u(rng), 5000.0 * u(rng), 300.0 * u(rng));
    const double speed = trial % 6 == 5 ? 300.0 * pos(rng) : 20.0 + 60.0 * pos(rng);
    e.heading_rad = kPi * u(rng);
    e.horizontal_speed_mps = speed;
    e.climb_rate_mps = trial % 3 == 1 ? 10.0 * u(rng) : 0.0;
    e.velocity_mps = Vec3(speed * std::cos(e.heading_rad), speed * std::sin(e.heading_rad), e.climb_rate_mps);
    e.ct_offset_m = Vec3(3.0 * u(rng), 3.0 * u(rng), 0.5 * u(rng));
    e.ca_offset_m = Vec3(3.0 * u(rng), 3.0 * u(rng), 0.5 * u(rng));
    e.ca_velocity_mps = e.velocity_mps + Vec3(u(rng), u(rng), 0.2 * u(rng));
    const double rates[] = {0.0, 1e-9, 1e-5, degToRad(3.0), degToRad(30.0)};
    e.turn_rate_rad_s = rates[trial % 5] * u(rng);
    const double accels[] = {0.0, 1e-6, 0.5, 3.0, 20.0};
    e.acceleration_mps2 = accels[(trial / 5) % 5] * Vec3(u(rng), u(rng), 0.3 * u(rng));
    e.reports = 5;
    for (const MotionModel m : {MotionModel::kConstantTurn, MotionModel::kConstantAcceleration}) {
      IntruderPrediction b;
      b.path = SampledPath(nodes, ds);
      b.tube.resize(nodes);
      predictIntruder(e, m, TubeParams{}, tables, nodes, b);
      const PathBounds plain = plainBounds(b.path);
      ASSERT_EQ(b.bounds.block, plain.block);
      ASSERT_EQ(b.bounds.blocks, plain.blocks);
      for (std::size_t c = 0; c < plain.blocks; ++c) {
        EXPECT_GE(b.bounds.bend[c], plain.bend[c]) << "trial " << trial << " model " << static_cast<int>(m) << " block " << c;
        EXPECT_LE(b.bounds.bend[c], plain.bend[c] * (1.0 + 1e-9) + 1e-6) << "trial " << trial << " model " << static_cast<int>(m);
        ++compared;
        if (plain.bend[c] > 1e-3) ++(m == MotionModel::kConstantTurn ? turning : accelerating);
      }
    }
  }
  // Not vacuous: bends well above round-off on both kinds.
  EXPECT_GT(compared, 30000);
  EXPECT_GT(turning, 5000);
  EXPECT_GT(accelerating, 5000);
}

// PathBounds::buildScaled reads a block's largest interval bend from the table made once (NodeTables::ca_bend_block)
// where that block is the same intervals, and measures it otherwise: the same bits as measuring every block, for
// the tables' own node count and every shorter path (Planner::setHorizon's), with the tables' CA bends and with a
// ramp whose largest in a block is its last interval (CA's fade, so a block cut short keeps its largest: only the ramp
// tells a partial block read from the table). Fails if a block cut short, or one of another block size, is read
// from the table.
TEST(PredictionBounds, TabledBlockBendsAreTheMeasuredOnes) {
  int compared = 0, tabled = 0;
  for (const std::size_t table_nodes : {std::size_t{2}, std::size_t{17}, std::size_t{61}, std::size_t{62}, std::size_t{130},
                                        std::size_t{200}}) {
    NodeTables tables;
    tables.build(table_nodes, 1.0, 20.0, TubeParams{});
    // The ramp and its block maxima as NodeTables makes them (the largest of each block of blockSize(table_nodes)).
    std::vector<double> ramp(table_nodes - 1);
    for (std::size_t j = 0; j < ramp.size(); ++j) ramp[j] = 0.25 * static_cast<double>(j + 1);
    const std::size_t block = PathBounds::blockSize(table_nodes);
    std::vector<double> ramp_most((ramp.size() + block - 1) / block, 0.0);
    for (std::size_t j = 0; j < ramp.size(); ++j) ramp_most[j / block] = std::max(ramp_most[j / block], ramp[j]);
    ASSERT_EQ(tables.ca_bend_block.size(), ramp_most.size());
    for (std::size_t nodes = 0; nodes <= table_nodes; ++nodes) {
      for (const auto& [bends, most] : {std::pair{std::span<const double>(tables.ca_bend), std::span<const double>(tables.ca_bend_block)},
                                        std::pair{std::span<const double>(ramp), std::span<const double>(ramp_most)}}) {
        PathBounds fast, measured;
        fast.buildScaled(nodes, bends, 3.5, 2e4, most);
        measured.buildScaled(nodes, bends, 3.5, 2e4);
        ASSERT_EQ(fast.block, measured.block);
        ASSERT_EQ(fast.blocks, measured.blocks);
        for (std::size_t c = 0; c < measured.blocks; ++c) {
          ASSERT_EQ(fast.bend[c], measured.bend[c]) << "tables of " << table_nodes << " nodes, " << nodes << " nodes, block " << c;
          ++compared;
        }
        tabled += fast.block == block ? 1 : 0;
      }
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(tabled, 250);
}

// A NaN in an estimate makes its bend NaN, which prunes nothing (blockAbove's tests are false on NaN).
TEST(PredictionBounds, NanEstimateBendsAreNan) {
  NodeTables tables;
  tables.build(61, 1.0, 20.0, TubeParams{});
  MotionEstimate e;
  e.horizontal_speed_mps = 50.0;
  e.velocity_mps = Vec3(50.0, 0.0, 0.0);
  e.ca_velocity_mps = e.velocity_mps;
  e.turn_rate_rad_s = std::numeric_limits<double>::quiet_NaN();
  e.acceleration_mps2 = Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  for (const MotionModel m : {MotionModel::kConstantTurn, MotionModel::kConstantAcceleration}) {
    IntruderPrediction b;
    b.path = SampledPath(61, 1.0);
    b.tube.resize(61);
    predictIntruder(e, m, TubeParams{}, tables, 61, b);
    for (std::size_t c = 0; c < b.bounds.blocks; ++c) EXPECT_TRUE(std::isnan(b.bounds.bend[c])) << static_cast<int>(m);
  }
}

// endsWithin is true only where the path predictIntruder makes ends strictly within the distance of the point (the
// planner drops such a member without making it): over seeded estimates whose CT and CA paths end near the CV line's
// end (turn rates and accelerations from none to a few times the threshold's, coordinates to 3e5 m out, horizons
// of 2 to 400 nodes), against the built path's end, with the planner's own comparison. It must also prove most of
// the near ones (the turn's stray is what it may not leave out: where the tangent line alone is within the distance
// and the helix is not, it must say false).
TEST(PredictionBounds, EndsWithinOnlyWhereTheBuiltPathDoes) {
  std::mt19937_64 rng(606);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  int proven = 0, near = 0, line_near_helix_far = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double ds = trial % 5 == 4 ? 2.0 : 1.0;
    const std::size_t nodes = trial % 3 == 0 ? 61 : static_cast<std::size_t>(2 + (trial * 37) % 400);
    NodeTables tables;
    tables.build(nodes, ds, 20.0, TubeParams{});
    MotionEstimate e;
    const Vec3 far = trial % 4 == 1 ? Vec3(3e5 * u(rng), 3e5 * u(rng), 3000.0) : Vec3::Zero();
    e.position_m = far + Vec3(5000.0 * u(rng), 5000.0 * u(rng), 300.0 * u(rng));
    const double speed = 20.0 + 60.0 * pos(rng);
    e.heading_rad = kPi * u(rng);
    e.horizontal_speed_mps = speed;
    e.climb_rate_mps = trial % 3 == 1 ? 5.0 * u(rng) : 0.0;
    e.velocity_mps = Vec3(speed * std::cos(e.heading_rad), speed * std::sin(e.heading_rad), e.climb_rate_mps);
    e.ct_offset_m = trial % 2 == 0 ? Vec3(Vec3::Zero()) : Vec3(0.2 * u(rng), 0.2 * u(rng), 0.05 * u(rng));
    e.ca_offset_m = e.ct_offset_m;
    e.ca_velocity_mps = e.velocity_mps;
    const double horizon = static_cast<double>(nodes - 1) * ds;
    // Turn rates and accelerations about those that move the end by the planner's 0.5 m.
    const double scale = std::pow(10.0, 2.0 * u(rng));
    e.turn_rate_rad_s = trial % 7 == 0 ? 0.0 : scale * u(rng) / (speed * horizon * horizon + 1.0);
    e.acceleration_mps2 = trial % 7 == 0 ? Vec3(Vec3::Zero()) : Vec3((scale / (tables.ca_position[nodes - 1] + 1.0)) * Vec3(u(rng), u(rng), 0.2 * u(rng)));
    IntruderPrediction cv;
    cv.path = SampledPath(nodes, ds);
    cv.tube.resize(nodes);
    predictIntruder(e, MotionModel::kConstantVelocity, TubeParams{}, tables, nodes, cv);
    const Vec3& point = cv.path.position(nodes - 1);
    EXPECT_TRUE(endsWithin(e, MotionModel::kConstantVelocity, tables, nodes, ds, point, 0.5)) << "trial " << trial;
    for (const MotionModel m : {MotionModel::kConstantTurn, MotionModel::kConstantAcceleration}) {
      IntruderPrediction b;
      b.path = SampledPath(nodes, ds);
      b.tube.resize(nodes);
      predictIntruder(e, m, TubeParams{}, tables, nodes, b);
      const bool within = (point - b.path.position(nodes - 1)).norm() < 0.5;  // Planner::predict's test
      const bool claimed = endsWithin(e, m, tables, nodes, ds, point, 0.5);
      if (claimed) {
        EXPECT_TRUE(within) << "trial " << trial << " model " << static_cast<int>(m);
      }
      if (within) ++near;
      if (claimed) ++proven;
      if (m == MotionModel::kConstantTurn && !within) {
        const Vec3 v0(speed * std::cos(e.heading_rad), speed * std::sin(e.heading_rad), e.climb_rate_mps);
        if ((e.position_m + e.ct_offset_m + v0 * horizon - point).norm() < 0.5) ++line_near_helix_far;
      }
    }
  }
  EXPECT_GT(near, 5000);
  EXPECT_GT(proven, near / 2);            // most of the near ones need not be built
  EXPECT_GT(line_near_helix_far, 1000);   // cases where leaving the stray out would claim a far path near
}

// The planner's set (Planner::predict): an intruder's models share one tube where it does not depend on the model
// (the windowed fit's, the misfit's raised deviation bound included), computed once; every node tube is still
// tubeRadius of its own prediction at the node, bit for bit, and every block's tube bound at least tubeRadius on a
// fine grid of the block. Over intruders seen turning, accelerating and flying straight, one to five reports.
TEST(PredictionBounds, PlannersNodeTubesAreTheTubeFormula) {
  std::mt19937_64 rng(66);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int nodes_checked = 0, shared = 0, misfits = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Planner planner(PlannerParams{}, TubeParams{}, model::FixedWingLimits{}, 1.0, 500.0, 2, 20.0);
    Tracker tracker(TrackerParams{}, 2);
    const Vec3 p0(3000.0 * u(rng), 3000.0 * u(rng), 100.0 * u(rng)), v0(60.0 * u(rng), 60.0 * u(rng), 2.0 * u(rng));
    const double rate = degToRad(8.0) * u(rng), accel = 1.5 * u(rng);
    // One intruder turning from the third report on (a misfit of the window), one accelerating along +x.
    const core::PlannedPath straight(p0, v0, 0.0), turning(p0 + 2.0 * v0, v0, rate);
    const int reports = 1 + trial % 5;
    for (int k = 0; k < reports; ++k) {
      const double t = k;
      const core::PlanSample turn = t <= 2.0 ? straight.at(t) : turning.at(t - 2.0);
      std::vector<core::IntruderState> s(2);
      s[0].id = 0;
      s[0].position_m = turn.position_m;
      s[0].velocity_mps = turn.velocity_mps;
      s[1].id = 1;
      s[1].position_m = -p0 + v0 * t + 0.5 * accel * t * t * Vec3(1, 0, 0);
      s[1].velocity_mps = v0 + accel * t * Vec3(1, 0, 0);
      tracker.update(t, s);
    }
    planner.predict(tracker.estimates());
    const auto set = planner.predictions();
    for (std::size_t i = 0; i < set.size(); ++i) {
      const IntruderPrediction& b = set[i];
      if (i > 0 && set[i - 1].intruder == b.intruder) ++shared;
      if (b.tube_params.horizontal_acceleration_mps2 != TubeParams{}.horizontal_acceleration_mps2) ++misfits;
      for (std::size_t k = 0; k < planner.nodes(); ++k) {
        const TubeRadius r = tubeRadius(b.tube_params, *b.estimate, b.model, static_cast<double>(k) * b.path.ds());
        ASSERT_EQ(b.tube[k].r_m, r.r_m) << "trial " << trial << " prediction " << i << " node " << k;
        ASSERT_EQ(b.tube[k].rate_mps, r.rate_mps) << "trial " << trial << " prediction " << i << " node " << k;
        ++nodes_checked;
      }
      for (std::size_t c = 0; c < b.bounds.blocks; ++c) {
        const std::size_t a = c * b.bounds.block, z = std::min(a + b.bounds.block, planner.nodes() - 1);
        for (int q = 0; q <= 64; ++q) {
          const double s = (static_cast<double>(a) + static_cast<double>(z - a) * q / 64.0) * b.path.ds();
          ASSERT_GE(b.bounds.tube[c], tubeRadius(b.tube_params, *b.estimate, b.model, s).r_m) << "trial " << trial << " block " << c;
        }
      }
    }
  }
  EXPECT_GT(nodes_checked, 400 * 61);
  EXPECT_GT(shared, 400);   // models sharing their intruder's tube
  EXPECT_GT(misfits, 100);  // with the misfit's raised deviation bound
}

// NodeTables::deviation_block is the largest deviation of each block's nodes, its first and last included, for
// node counts about the block sizes and a deviation bound that turns linear inside the horizon (t = dv / a = 4 s).
// Fails if a block's end node is left out or the blocks are shifted.
TEST(PredictionBounds, DeviationBlocksAreTheirNodesLargest) {
  TubeParams tube;
  tube.horizontal_acceleration_mps2 = 2.5;
  tube.horizontal_velocity_mps = 10.0;
  int compared = 0;
  for (const std::size_t nodes : {std::size_t{2}, std::size_t{9}, std::size_t{10}, std::size_t{61}, std::size_t{130}, std::size_t{200}}) {
    NodeTables tables;
    tables.build(nodes, 0.5, 20.0, tube);
    const std::size_t block = PathBounds::blockSize(nodes);
    ASSERT_EQ(tables.deviation_block.size(), tables.ca_bend_block.size());
    for (std::size_t c = 0; c < tables.deviation_block.size(); ++c) {
      double most = 0.0;
      for (std::size_t k = c * block; k <= std::min((c + 1) * block, nodes - 1); ++k) most = std::max(most, tables.deviation[k].r_m);
      ASSERT_EQ(tables.deviation_block[c], most) << nodes << " nodes, block " << c;
      ++compared;
    }
  }
  EXPECT_GT(compared, 20);
}

// With exact reports (no sigma) predictIntruder takes the node tubes from NodeTables' deviation and a block's
// largest node tube from NodeTables::deviation_block: the same bits, node tubes and block bounds, as with tables of
// another deviation bound, which hold nothing of this tube (each node's deviation computed then), for each model,
// tube and node count up to the tables'. Fails if the copy or the block table is off by a node or a block.
TEST(PredictionBounds, ExactReportTubesFromTheTablesAreTheComputedOnes) {
  TubeParams switching;  // the deviation's a s^2 / 2 part ends at 2 s
  switching.horizontal_acceleration_mps2 = 2.5;
  switching.horizontal_velocity_mps = 5.0;
  TubeParams still;  // no vertical deviation
  still.vertical_acceleration_mps2 = 0.0;
  int compared = 0;
  for (const TubeParams& tube : {TubeParams{}, switching, still}) {
    TubeParams other = tube;
    other.horizontal_velocity_mps += 1.0;
    for (const std::size_t table_nodes : {std::size_t{2}, std::size_t{17}, std::size_t{61}, std::size_t{62}}) {
      NodeTables tables, unrelated;
      tables.build(table_nodes, 1.0, 20.0, tube);
      unrelated.build(table_nodes, 1.0, 20.0, other);
      MotionEstimate e;
      e.position_m = Vec3(1200.0, -300.0, 50.0);
      e.velocity_mps = Vec3(-40.0, 25.0, 1.0);
      e.horizontal_speed_mps = std::hypot(-40.0, 25.0);
      e.heading_rad = std::atan2(25.0, -40.0);
      e.climb_rate_mps = 1.0;
      e.turn_rate_rad_s = 0.05;
      e.ca_velocity_mps = e.velocity_mps;
      e.acceleration_mps2 = Vec3(0.5, -0.25, 0.0);
      for (std::size_t nodes = 0; nodes <= table_nodes; ++nodes) {
        for (std::size_t m = 0; m < kMotionModels; ++m) {
          IntruderPrediction fast, computed;
          for (IntruderPrediction* b : {&fast, &computed}) {
            b->path = SampledPath(table_nodes, 1.0);
            b->tube.resize(table_nodes);
          }
          predictIntruder(e, static_cast<MotionModel>(m), tube, tables, nodes, fast);
          predictIntruder(e, static_cast<MotionModel>(m), tube, unrelated, nodes, computed);
          for (std::size_t k = 0; k < nodes; ++k) {
            ASSERT_EQ(std::bit_cast<std::uint64_t>(fast.tube[k].r_m), std::bit_cast<std::uint64_t>(computed.tube[k].r_m)) << nodes << " nodes, node " << k;
            ASSERT_EQ(std::bit_cast<std::uint64_t>(fast.tube[k].rate_mps), std::bit_cast<std::uint64_t>(computed.tube[k].rate_mps)) << nodes << " nodes, node " << k;
          }
          ASSERT_EQ(fast.bounds.blocks, computed.bounds.blocks);
          for (std::size_t c = 0; c < fast.bounds.blocks; ++c) {
            ASSERT_EQ(std::bit_cast<std::uint64_t>(fast.bounds.tube[c]), std::bit_cast<std::uint64_t>(computed.bounds.tube[c])) << nodes << " nodes, block " << c;
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 500);
}

// PathBounds::build's and buildScaled's blocks cover a path's intervals with none to spare, for every node count up
// to the largest the blocks hold (block sizes 8 and more): clearance() prunes only where they do. Fails if a last,
// short block is dropped or one too many is counted.
TEST(PredictionBounds, BlocksCoverTheIntervalsExactly) {
  int compared = 0;
  for (std::size_t nodes = 0; nodes <= 8 * PathBounds::kMaxBlocks * 3 + 1; ++nodes) {
    SampledPath path(std::max<std::size_t>(nodes, 1), 1.0);
    path.resize(nodes);
    for (std::size_t k = 0; k < nodes; ++k) {
      path.position(k) = Vec3(static_cast<double>(k), 0.0, 0.0);
      path.velocity(k) = Vec3(1.0, 0.0, 0.0);
    }
    const std::vector<double> bends(nodes > 1 ? nodes - 1 : 0, 1.0);
    PathBounds built, scaled;
    built.build(path);
    scaled.buildScaled(nodes, bends, 1.0, 1.0);
    const std::size_t intervals = nodes > 1 ? nodes - 1 : 0;
    for (const PathBounds* b : {&built, &scaled}) {
      ASSERT_EQ(b->block, PathBounds::blockSize(nodes));
      ASSERT_GE(b->blocks * b->block, intervals) << nodes << " nodes";
      ASSERT_LT(b->blocks == 0 ? 0 : (b->blocks - 1) * b->block, intervals == 0 ? 1 : intervals) << nodes << " nodes";
      ASSERT_LE(b->blocks, PathBounds::kMaxBlocks);
      ++compared;
    }
  }
  EXPECT_GT(compared, 700);
}

}  // namespace
}  // namespace deconflict::robust

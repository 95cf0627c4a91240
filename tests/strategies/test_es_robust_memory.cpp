// What an es-robust aircraft takes (docs/swarm.md section 6.5): the heap its instance asks for when it is built, by
// component, at the track capacity a swarm gives it (tracksForNeighbours(K, 1 s, 5 s) for K neighbours shown), and
// what its thread's planner workspace (the predictions of one decision, shared by the thread's aircraft) takes. The
// figures are the bytes operator new is asked for (tests/support/allocation_counter.hpp), not the allocator's
// rounding; printed, and bounded so that a buffer that grows shows here.
#include "test_support.hpp"

#include <deconflict/robust/planner.hpp>
#include <deconflict/robust/tracker.hpp>
#include <deconflict/strategies/es_robust.hpp>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>

namespace deconflict::strategies {
namespace {

struct Heap {
  long bytes = 0;
  long allocations = 0;
};

template <class Build>
Heap heapOf(Build&& build) {
  g_allocated_bytes = 0;
  g_allocations = 0;
  g_counting = true;
  auto built = build();
  g_counting = false;
  (void)built;
  return {g_allocated_bytes.load(), g_allocations.load()};
}

struct Parts {
  Heap tracker, planner, workspace, instance;
};

Parts partsFor(std::size_t neighbours) {
  const std::size_t tracks = tracksForNeighbours(neighbours, 1.0, robust::TrackerParams{}.drop_after_s);
  StrategyContext c = testing::context(Vec3::Zero(), Vec3(50.0, 0.0, 0.0), tracks);
  const EsRobustParams p = EsRobustParams::fromContext(c);
  Parts parts;
  parts.tracker = heapOf([&] { return std::make_unique<robust::Tracker>(p.tracker, tracks); });
  // The instance's planner: its predictions live in the thread's workspace (robust::Planner::Workspace::kThread).
  parts.planner = heapOf([&] {
    return std::make_unique<robust::Planner>(p.planner, p.tube, c.limits, c.guidance.t_sam_s,
                                             c.guidance.avoidance.alertThreshold(), tracks,
                                             p.tracker.acceleration_persistence_s, robust::Planner::Workspace::kThread);
  });
  // The workspace a thread's decisions share, at this capacity: what a planner of its own holds besides.
  const std::size_t nodes = robust::Planner(p.planner, p.tube, c.limits, c.guidance.t_sam_s,
                                            c.guidance.avoidance.alertThreshold(), 1, p.tracker.acceleration_persistence_s)
                                .nodes();
  parts.workspace = heapOf([&] {
    robust::PlannerWorkspace w;  // its buffers only (a thread's is a thread_local)
    w.reserve(robust::kMotionModels * tracks, tracks, nodes, p.planner.node_spacing_s);
    return w;
  });
  parts.instance = heapOf([&] { return makeStrategy("es-robust", c); });
  std::printf("es-robust, %zu neighbours (%zu track slots): tracker %ld B in %ld allocations (%.0f B per slot), "
              "planner %ld B in %ld, the rest %ld B: instance %ld B in %ld; the thread's planner workspace %ld B in "
              "%ld (%.0f B per prediction slot)\n",
              neighbours, tracks, parts.tracker.bytes, parts.tracker.allocations,
              static_cast<double>(parts.tracker.bytes) / static_cast<double>(tracks), parts.planner.bytes,
              parts.planner.allocations, parts.instance.bytes - parts.tracker.bytes - parts.planner.bytes,
              parts.instance.bytes, parts.instance.allocations, parts.workspace.bytes, parts.workspace.allocations,
              static_cast<double>(parts.workspace.bytes) / static_cast<double>(robust::kMotionModels * tracks));
  return parts;
}

// Nothing of an instance grows with the swarm: it is its tracks, linear in the neighbours; their predictions are
// its thread's.
TEST(EsRobustMemory, AnAircraftIsItsTracksAndTheirPredictions) {
  const Parts k8 = partsFor(8), k16 = partsFor(16);
  EXPECT_GT(k16.tracker.bytes, k8.tracker.bytes);
  EXPECT_GT(k16.workspace.bytes, k8.workspace.bytes);
  // Linear in the track slots: twice the slots, twice the bytes but for what does not depend on them (< 32 kB).
  EXPECT_LT(std::abs(k16.instance.bytes - 2 * k8.instance.bytes), 32 * 1024);
  // The planner of an instance holds no prediction: its fixed part only (node tables, scratch path, predictor).
  EXPECT_LT(k16.planner.bytes, 32 * 1024);
  EXPECT_EQ(k16.planner.bytes, k8.planner.bytes);
  EXPECT_LT(k16.instance.bytes - k16.tracker.bytes - k16.planner.bytes, 64 * 1024);
  // The figures of docs/swarm.md section 6.5 at the default 16 neighbours (96 track slots).
  EXPECT_LE(k16.tracker.bytes, 710'000);  // 688,400 B (main at 7b2bec1: 1,270,544)
  EXPECT_LE(k16.instance.bytes, 740'000);  // 714,606 B (mem6 b99f800: 2,039,502)
  EXPECT_LE(k16.workspace.bytes, 1'360'000);  // 1,325,424 B per thread (in every instance before mem7)
}

// A planner with a workspace of its own holds exactly what the shared one moves out of the aircraft.
TEST(EsRobustMemory, AThreadsWorkspaceIsWhatAnOwnPlannerHoldsBeside) {
  for (const std::size_t neighbours : {std::size_t{8}, std::size_t{16}}) {
    const std::size_t tracks = tracksForNeighbours(neighbours, 1.0, robust::TrackerParams{}.drop_after_s);
    StrategyContext c = testing::context(Vec3::Zero(), Vec3(50.0, 0.0, 0.0), tracks);
    const EsRobustParams p = EsRobustParams::fromContext(c);
    const auto build = [&](robust::Planner::Workspace w) {
      return heapOf([&] {
        return std::make_unique<robust::Planner>(p.planner, p.tube, c.limits, c.guidance.t_sam_s,
                                                 c.guidance.avoidance.alertThreshold(), tracks,
                                                 p.tracker.acceleration_persistence_s, w);
      });
    };
    const Heap own = build(robust::Planner::Workspace::kOwn), shared = build(robust::Planner::Workspace::kThread);
    const Parts parts = partsFor(neighbours);
    EXPECT_EQ(own.bytes - shared.bytes, parts.workspace.bytes) << neighbours;
  }
}

}  // namespace
}  // namespace deconflict::strategies

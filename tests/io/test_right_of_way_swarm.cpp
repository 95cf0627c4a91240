// es-robust's crowd swaps with the rules of the air, flown as `deconflict swarm` flies them (io::runSwarm: the
// generated scenario read back from its YAML, so the figures are the command's, docs/swarm.md 6.2.6).
#include <deconflict/io/traffic.hpp>

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>

namespace deconflict::io {
namespace {

// Circle swaps that es-robust kept apart but finished late before its vertical side in a crowd under a rule was the
// rule's sense against the nearest intruder shown at each decision (docs/swarm.md 6.2.6, swap8's Pn+step2; main
// 2e154a5: 14 aircraft 1.438 x, 24 aircraft 1.462 x its straight-line time): no loss of separation, every aircraft
// arrives, the last within 1.3 x (measured 1.100 and 1.124).
TEST(RightOfWayFlight, CrowdSwapsOnTheCircleWithTheRulesOfTheAirArriveInTime) {
  for (const std::size_t n : {14u, 24u}) {
    eval::WorkloadParams p;
    p.agents = n;
    p.right_of_way = "rules-of-the-air";
    TrafficRunOptions options;
    options.tool = "deconflict swarm";
    const SwarmRun r = runSwarm("circle", p, "es-robust", std::filesystem::path(), options);
    EXPECT_EQ(r.summary.los_pairs, 0u) << n;
    EXPECT_EQ(r.summary.nmac_pairs, 0u) << n;
    EXPECT_EQ(r.summary.arrived, n) << n;
    EXPECT_LE(r.summary.max_arrival_ratio, 1.3) << n;
  }
}

}  // namespace
}  // namespace deconflict::io

// Golden regression of the paper's seven cases and Table 8 (section VIII), flown through the whole stack.
// Stored values are ours (from `deconflict paper`), not the paper's: the paper's own figures sit beside them
// in paper.json, and docs/paper-notes.md explains every difference. Tolerances: 0.05 m on distances (far
// below any physical meaning, above libm differences), exact sample counts on durations.
//
// The blocks between the BEGIN GOLDEN and END GOLDEN comments are generated. After a change that moves the
// simulation on purpose, rebuild and run
//     scripts/regenerate-paper-golden.sh --build build --write
// (without --write it prints the blocks), then say in the commit why the figures moved.
#include <deconflict/eval/paper.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/strategies/registry.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

namespace deconflict::eval {
namespace {

namespace fs = std::filesystem;

struct Golden {
  int number;
  double d_min_minus_r_safe_m, t_d_min_s, avoidance_s, recovery_s;
};

sim::Scenario paperCase(int n) {
  return io::loadScenario(fs::path(DECONFLICT_SOURCE_DIR) / "scenarios/paper" / ("case" + std::to_string(n) + ".yaml"))
      .scenario;
}

const PaperRun& paper() {
  static const PaperRun r = [] {
    std::vector<sim::Scenario> cases;
    for (const PaperCase& c : paperCases()) cases.push_back(paperCase(c.number));
    return runPaper(cases);
  }();
  return r;
}

TEST(PaperRegression, SevenCasesMatchTheStoredValues) {
  // BEGIN GOLDEN CASES: written by scripts/regenerate-paper-golden.sh --write; do not edit by hand.
  const Golden golden[] = {
      {1, 44.673097, 26.31, 20, 49},
      {2, 1.177699, 24.27, 12, 35},
      {3, 2.309252, 29.43, 15, 41},
      {4, 4.523353, 31.98, 32, 45},
      {5, 4.368676, 27.93, 29, 27},
      {6, 986.595409, 62.02, 61, 68},
      {7, 39.903269, 26.32, 20, 48},
  };
  // END GOLDEN CASES
  const auto& cases = paper().cases;
  ASSERT_EQ(cases.size(), 7u);
  for (const Golden& g : golden) {
    const PaperCaseResult& c = cases[static_cast<std::size_t>(g.number - 1)];
    SCOPED_TRACE("case " + std::to_string(g.number));
    ASSERT_EQ(c.paper.number, g.number);
    EXPECT_NEAR(c.measured.d_min_minus_r_safe_m.value(), g.d_min_minus_r_safe_m, 0.05);
    EXPECT_NEAR(c.measured.t_d_min_s.value(), g.t_d_min_s, 0.02);
    EXPECT_DOUBLE_EQ(c.measured.avoidance_duration_s.value(), g.avoidance_s);
    // Recovery completed: its duration exists.
    EXPECT_DOUBLE_EQ(c.measured.recovery_duration_s.value(), g.recovery_s);
    // What the paper promises: no loss of separation, commands within limits.
    EXPECT_FALSE(c.loss_of_separation);
    EXPECT_TRUE(c.commands_within_limits);
    // Every case is a real conflict without avoidance.
    EXPECT_LT(c.no_avoidance_d_min_minus_r_safe_m, 0.0);
  }
}

// The paper run's es-robust column: separation kept in every case, within the limits, and the same golden d_min as
// the strategy's own regression (tests/strategies/test_es_robust.cpp); es's whole run agrees with its first episode
// wherever the first episode holds the run's closest approach.
TEST(PaperRegression, EsRobustKeepsSeparationInEveryCase) {
  for (const PaperCaseResult& c : paper().cases) {
    SCOPED_TRACE("case " + std::to_string(c.paper.number));
    EXPECT_EQ(c.es_robust.strategy, "es-robust");
    EXPECT_FALSE(c.es_robust.loss_of_separation);
    EXPECT_GT(c.es_robust.d_min_minus_r_safe_m, 0.0);
    EXPECT_TRUE(c.es_robust.commands_within_limits);
    EXPECT_GT(c.es_robust.time_off_plan_s, 0.0);  // every case is a real conflict: it manoeuvres
    EXPECT_EQ(c.es.strategy, "es");
    EXPECT_LE(c.es.d_min_minus_r_safe_m, c.measured.d_min_minus_r_safe_m.value() + 1e-9);
  }
}

TEST(PaperRegression, CasesOneToThreeMeetNearTheTopOfTheCircleWithoutAvoidance) {
  for (int n = 1; n <= 3; ++n) {
    const sim::Scenario s = paperCase(n);
    auto none = strategies::makeStrategy("none", s);
    const sim::RunResult r = sim::simulate(s, *none, nullptr);
    EXPECT_NEAR(r.metrics.t_d_min_s, 30.0, 2.0) << n;
    const Vec3 p = s.ownship.plan().at(r.metrics.t_d_min_s).position_m;
    EXPECT_NEAR(p.x(), 0.0, 150.0) << n;
    EXPECT_NEAR(p.y(), 983.0, 150.0) << n;
  }
}

TEST(PaperRegression, Table8MatchesTheStoredValues) {
  // BEGIN GOLDEN TABLE 8: written by scripts/regenerate-paper-golden.sh --write; do not edit by hand.
  const double golden[] = {
      -2.22634,  // r_safe 185.32 m, c_r 0.01
      -0.600685,  // r_safe 370.64 m, c_r 0.01
      1.177303,  // r_safe 555.96 m, c_r 0.01
      3.00835,  // r_safe 741.28 m, c_r 0.01
      4.853373,  // r_safe 926.6 m, c_r 0.01
      1.506379,  // r_safe 185.32 m, c_r 0.03
      6.837913,  // r_safe 370.64 m, c_r 0.03
      12.316947,  // r_safe 555.96 m, c_r 0.03
      17.903812,  // r_safe 741.28 m, c_r 0.03
      23.563255,  // r_safe 926.6 m, c_r 0.03
  };
  // END GOLDEN TABLE 8
  const auto& rows = paper().table8;
  ASSERT_EQ(rows.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_NEAR(rows[i].measured_m.value(), golden[i], 0.05) << "row " << i;
    // Within about 1 m of the paper across the table.
    EXPECT_NEAR(rows[i].measured_m.value(), rows[i].row.paper_m, 1.0) << "row " << i;
  }
}

}  // namespace
}  // namespace deconflict::eval

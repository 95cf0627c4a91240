// The encounter generator, its model file, and an encounter as a scenario YAML (the replay's round trip).
#include <deconflict/encounters/generator.hpp>
#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/strategies/registry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace deconflict {
namespace {

using encounters::EncounterModel;
using encounters::MotionType;

const std::string kDefaultModel = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml";

EncounterModel defaultModel() { return io::loadEncounterModel(kDefaultModel); }

bool sameScenario(const sim::Scenario& a, const sim::Scenario& b) {
  if (a.intruders.size() != b.intruders.size()) return false;
  if (a.ownship.position_m != b.ownship.position_m || a.ownship.velocity_mps != b.ownship.velocity_mps ||
      a.ownship.heading_rate_rad_s != b.ownship.heading_rate_rad_s)
    return false;
  if (a.guidance.avoidance.r_safe_m != b.guidance.avoidance.r_safe_m || a.guidance.avoidance.c_r != b.guidance.avoidance.c_r)
    return false;
  for (std::size_t i = 0; i < a.intruders.size(); ++i) {
    const auto& x = a.intruders[i].motion;
    const auto& y = b.intruders[i].motion;
    if (x.position_m != y.position_m || x.velocity_mps != y.velocity_mps || x.heading_rate_rad_s != y.heading_rate_rad_s ||
        x.acceleration_mps2 != y.acceleration_mps2 || x.acceleration_period_s != y.acceleration_period_s ||
        x.acceleration_knots_mps2 != y.acceleration_knots_mps2 ||
        x.acceleration_knot_interval_s != y.acceleration_knot_interval_s)
      return false;
  }
  return true;
}

// ---- generator -------------------------------------------------------------------------------------------------

TEST(EncounterGenerator, BuiltClosestApproachIsAStationaryRangeAtTheDrawnMiss) {
  const EncounterModel model = defaultModel();
  for (std::uint64_t index = 0; index < 300; ++index) {
    const auto e = encounters::generateEncounter(model, 11, index);
    const core::PlannedPath plan = e.scenario.ownship.plan();
    ASSERT_EQ(e.draws.size(), e.scenario.intruders.size());
    for (std::size_t i = 0; i < e.draws.size(); ++i) {
      const auto& d = e.draws[i];
      const core::PlanSample own = plan.at(d.t_ca_s);
      Vec3 p, v;
      e.scenario.intruders[i].motion.stateAt(d.t_ca_s, p, v);
      const Vec3 r = p - own.position_m;
      EXPECT_NEAR(r.norm(), d.miss_m, 1e-6) << "index " << index << " intruder " << i;
      // Range rate zero at t_ca: R . V_rel = 0 (relative to |R| |V_rel|).
      EXPECT_NEAR(r.dot(v - own.velocity_mps) / (r.norm() * (v - own.velocity_mps).norm() + 1e-12), 0.0, 1e-9);
      EXPECT_NEAR(v.norm(), d.speed_mps, 1e-6);
      EXPECT_LT(d.miss_m, model.miss_max_fraction * e.scenario.guidance.avoidance.r_safe_m);  // a real conflict
    }
  }
}

TEST(EncounterGenerator, WithoutAvoidanceTheClosestApproachHappensWherePlaced) {
  // Flown with `none`: against a constant-velocity intruder and a straight plan the relative motion is a line, so
  // the built approach is the global minimum: same distance, same time. With any motion the distance never exceeds
  // the built miss (the approach is at least that close) and every encounter is a loss of separation.
  const EncounterModel model = defaultModel();
  int exact_checked = 0;
  for (std::uint64_t index = 0; index < 300; ++index) {
    const auto e = encounters::generateEncounter(model, 3, index);
    auto none = strategies::makeStrategy("none", e.scenario);
    const auto o = eval::flyEncounter(e.scenario, *none);
    EXPECT_TRUE(o.loss_of_separation) << "index " << index;
    for (std::size_t i = 0; i < e.draws.size(); ++i) {
      const auto& d = e.draws[i];
      EXPECT_LE(o.intruder_d_min_m[i], d.miss_m + 1e-3) << "index " << index;
      const bool line = e.scenario.ownship.heading_rate_rad_s == 0.0 && d.motion == MotionType::kNone;
      if (line) {
        EXPECT_NEAR(o.intruder_d_min_m[i], d.miss_m, 1e-3) << "index " << index;
        ++exact_checked;
      }
    }
  }
  EXPECT_GT(exact_checked, 20);
}

// The near-miss model: every built miss in [1.2, 3) r_safe, and flown with `none` no intruder ever comes within
// 1.2 r_safe (the plan clearance is checked every t_sam / 10; the continuous minimum may dip below by the sampling's
// curvature term, a few centimetres at these speeds).
TEST(EncounterGenerator, NearMissModelHasNoRealConflict) {
  const EncounterModel model =
      io::loadEncounterModel(std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/near-miss.yaml");
  EXPECT_EQ(model.miss_min_fraction, 1.2);
  for (std::uint64_t index = 0; index < 300; ++index) {
    const auto e = encounters::generateEncounter(model, 2, index);
    const double r_safe = e.scenario.guidance.avoidance.r_safe_m;
    auto none = strategies::makeStrategy("none", e.scenario);
    const auto o = eval::flyEncounter(e.scenario, *none);
    EXPECT_FALSE(o.loss_of_separation) << "index " << index;
    for (std::size_t i = 0; i < e.draws.size(); ++i) {
      EXPECT_GE(e.draws[i].miss_m, 1.2 * r_safe) << "index " << index;
      EXPECT_LT(e.draws[i].miss_m, 3.0 * r_safe) << "index " << index;
      EXPECT_GT(o.intruder_d_min_m[i], 1.2 * r_safe - 0.1) << "index " << index;
    }
  }
}

TEST(EncounterGenerator, ReproducibleFromSeedAndIndexAlone) {
  const EncounterModel model = defaultModel();
  std::vector<encounters::Encounter> forward;
  for (std::uint64_t i = 0; i < 50; ++i) forward.push_back(encounters::generateEncounter(model, 42, i));
  for (std::uint64_t i = 50; i-- > 0;) {
    const auto again = encounters::generateEncounter(model, 42, i);
    EXPECT_TRUE(sameScenario(again.scenario, forward[i].scenario)) << "index " << i;
    EXPECT_EQ(again.scenario.name, forward[i].scenario.name);
  }
  EXPECT_FALSE(sameScenario(forward[0].scenario, forward[1].scenario));
  EXPECT_FALSE(sameScenario(forward[0].scenario, encounters::generateEncounter(model, 43, 0).scenario));
}

TEST(EncounterGenerator, IntrudersStartOutsideTheAlertRangeAndEveryMotionTypeOccurs) {
  const EncounterModel model = defaultModel();
  std::array<int, encounters::kMotionTypeCount> seen{};
  std::array<int, 4> counts{};
  for (std::uint64_t index = 0; index < 500; ++index) {
    const auto e = encounters::generateEncounter(model, 5, index);
    ++counts[e.draws.size()];
    const double alert = e.scenario.guidance.avoidance.alertThreshold();
    for (std::size_t i = 0; i < e.draws.size(); ++i) {
      ++seen[static_cast<std::size_t>(e.draws[i].motion)];
      Vec3 p, v;
      e.scenario.intruders[i].motion.stateAt(0.0, p, v);
      EXPECT_GE(p.norm(), model.min_initial_range_factor * alert);
    }
    EXPECT_NO_THROW(e.scenario.validate());
  }
  for (int s : seen) EXPECT_GT(s, 50);
  EXPECT_GT(counts[1], counts[2]);
  EXPECT_GT(counts[2], counts[3]);
  EXPECT_GT(counts[3], 0);
}

TEST(EncounterGenerator, CounterRngIsUniformAndPortable) {
  encounters::CounterRng a(1, 2), b(1, 2), c(1, 3);
  EXPECT_EQ(a.next(), b.next());
  EXPECT_NE(a.next(), c.next());
  double sum = 0.0;
  encounters::CounterRng r(9, 9);
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000.0, 0.5, 0.005);
}

// ---- intruder knot profile (the motion the generator's accelerating kinds use) ------------------------------------

TEST(IntruderKnotProfile, MatchesNumericalIntegrationOfTheAcceleration) {
  model::IntruderMotion m;
  m.position_m = Vec3(10, -20, 300);
  m.velocity_mps = Vec3(40, 10, 1);
  m.acceleration_knot_interval_s = 7.0;
  m.acceleration_knots_mps2 = {Vec3(1, 0, 0), Vec3(-1, 2, 0.5), Vec3(0.5, -1, -0.2), Vec3(0, 0, 0.1)};
  // Trapezoid-free check: integrate a(t) with fine midpoint steps.
  Vec3 p = m.position_m, v = m.velocity_mps;
  const double h = 1e-4;
  for (int k = 0; k < 400000; ++k) {
    const double t = (k + 0.5) * h;
    const Vec3 a = m.accelerationAt(t);
    p += v * h + 0.5 * a * h * h;
    v += a * h;
  }
  Vec3 pe, ve;
  m.stateAt(40.0, pe, ve);
  EXPECT_LT((pe - p).norm(), 1e-5);
  EXPECT_LT((ve - v).norm(), 1e-7);
}

// ---- replay: the scenario YAML round trip --------------------------------------------------------------------------

TEST(EncounterReplay, ScenarioYamlLoadsBackBitForBitAndReproducesDMin) {
  const EncounterModel model = defaultModel();
  const auto dir = std::filesystem::temp_directory_path() / "deconflict-test-replay";
  std::filesystem::create_directories(dir);
  for (std::uint64_t index = 0; index < 30; ++index) {
    const auto e = encounters::generateEncounter(model, 2, index);
    const auto path = dir / ("enc" + std::to_string(index) + ".yaml");
    std::ofstream(path) << io::encounterScenarioYaml(e, "es");
    const io::LoadedScenario loaded = io::loadScenario(path);
    ASSERT_TRUE(sameScenario(loaded.scenario, e.scenario)) << "index " << index;
    auto a = strategies::makeStrategy("es", e.scenario);
    auto b = strategies::makeStrategy("es", loaded.scenario);
    EXPECT_EQ(eval::flyEncounter(e.scenario, *a).d_min_m, eval::flyEncounter(loaded.scenario, *b).d_min_m);
  }
}

// ---- model file errors ---------------------------------------------------------------------------------------------

std::string errorOf(const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / "deconflict-test-bad-model.yaml";
  std::ofstream(path) << text;
  try {
    (void)io::loadEncounterModel(path);
  } catch (const io::ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(EncounterModelFile, DefaultFileIsTheBuiltInDefault) {
  const EncounterModel file = defaultModel();
  const EncounterModel built;
  EXPECT_EQ(file.r_safe_m.lo, built.r_safe_m.lo);
  EXPECT_EQ(file.intruder_count_weights, built.intruder_count_weights);
  EXPECT_EQ(file.motion_weights, built.motion_weights);
  EXPECT_NEAR(file.turn_rate_rad_s.hi, built.turn_rate_rad_s.hi, 1e-15);
  EXPECT_NEAR(file.encounter_angle_rad.lo, built.encounter_angle_rad.lo, 1e-15);
}

TEST(EncounterModelFile, BadFilesNameFileLineAndKey) {
  EXPECT_NE(errorOf("name: x\nbogus: 3\n").find("deconflict-test-bad-model.yaml:2: bogus: unknown key"), std::string::npos)
      << errorOf("name: x\nbogus: 3\n");
  const std::string reversed = errorOf("ownship:\n  speed_mps: [60, 40]\n");
  EXPECT_NE(reversed.find(":2: ownship.speed_mps: lo 60 must be <= hi 40"), std::string::npos) << reversed;
  const std::string word = errorOf("intruders:\n  t_ca_s: soon\n");
  EXPECT_NE(word.find(":2: intruders.t_ca_s: expected a number"), std::string::npos) << word;
  const std::string prob = errorOf("ownship:\n  turn_probability: 1.5\n");
  EXPECT_NE(prob.find(":2: ownship.turn_probability: must be in [0, 1]"), std::string::npos) << prob;
  const std::string weight = errorOf("motion:\n  weights: {none: 1, spiral: 2}\n");
  EXPECT_NE(weight.find(":2: motion.weights.spiral: unknown key"), std::string::npos) << weight;
  const std::string cross = errorOf("duration_s: 50\nintruders:\n  t_ca_s: [30, 70]\n");
  EXPECT_NE(cross.find("t_ca_s.hi = 70 must be <= 50"), std::string::npos) << cross;
  const std::string band = errorOf("intruders:\n  miss_min_fraction: 2\n  miss_max_fraction: 1.5\n");
  EXPECT_NE(band.find("miss_max_fraction = 1.5 must be in (miss_min_fraction = 2, 10]"), std::string::npos) << band;
  const std::string negative = errorOf("intruders:\n  plan_clearance_min_fraction: -1\n");
  EXPECT_NE(negative.find(":2: intruders.plan_clearance_min_fraction"), std::string::npos) << negative;
  const std::string missing = errorOf("[");
  EXPECT_NE(missing.find("syntax"), std::string::npos) << missing;
  try {
    (void)io::loadEncounterModel("/nonexistent/model.yaml");
    ADD_FAILURE();
  } catch (const io::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.yaml: cannot open the file"), std::string::npos);
  }
}

TEST(EncounterModelFile, ValuesPastTheirBoundsNameTheKeyAndTheBound) {
  const std::string r_safe = errorOf("r_safe_m: [100, 1e9]\n");
  EXPECT_NE(r_safe.find(":1: r_safe_m[1]: r_safe 1e+09 m exceeds the bound 1e+05 m"), std::string::npos) << r_safe;
  const std::string speed = errorOf("intruders:\n  speed_mps: [30, 1e300]\n");
  EXPECT_NE(speed.find(":2: intruders.speed_mps[1]: speed 1e+300 m/s exceeds the bound 1000 m/s"), std::string::npos)
      << speed;
  const std::string duration = errorOf("duration_s: 1e9\n");
  EXPECT_NE(duration.find(":1: duration_s: duration 1e+09 s exceeds the bound 1e+06 s"), std::string::npos) << duration;
}

}  // namespace
}  // namespace deconflict

// Scenario files: the paper's load, and every kind of bad value stops the load with file, line and key.
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/scenario.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>

namespace deconflict::io {
namespace {

namespace fs = std::filesystem;

const std::string kGood = R"(name: good
duration_s: 100
dt_s: 0.01
t_sam_s: 1
avoidance:
  r_safe_m: 556
  c_r: 0.01
  mode: auto
ownship:
  id: a
  position_m: [-983.1, 0, 50]
  velocity_mps: [0, 51.5, 5]
  heading_rate_rad_s: -0.0523
intruders:
  - id: b
    position_m: [0, 3165.6, 50]
    velocity_mps: [0, -51.5, 5]
    acceleration_mps2: [0, -2, 0]
    acceleration_period_s: 120
)";

fs::path writeFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "deconflict_test_scenario";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// Loads `text` and expects a ScenarioError at `line` naming `key`, whose message contains `what`.
void expectError(const std::string& text, int line, const std::string& key, const std::string& what) {
  // One file per test: ctest runs the tests of this file in parallel processes.
  const fs::path p = writeFile(std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".yaml",
                               text);
  try {
    loadScenario(p);
    ADD_FAILURE() << "no error for key " << key;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p.string() + ":" + std::to_string(line)), std::string::npos) << e.what();
  }
}

TEST(LoadScenario, PaperCasesLoadWithTheirCorrections) {
  for (int n = 1; n <= 7; ++n) {
    const LoadedScenario s =
        loadScenario(fs::path(DECONFLICT_SOURCE_DIR) / "scenarios/paper" / ("case" + std::to_string(n) + ".yaml"));
    EXPECT_EQ(s.scenario.name, "case" + std::to_string(n));
    EXPECT_FALSE(s.scenario.intruders.empty());
  }
  const LoadedScenario c1 = loadScenario(writeFile("good.yaml", kGood));
  EXPECT_DOUBLE_EQ(c1.scenario.ownship.heading_rate_rad_s, -0.0523);
  EXPECT_DOUBLE_EQ(c1.scenario.guidance.avoidance.alertThreshold(), 561.56);
  EXPECT_DOUBLE_EQ(c1.scenario.intruders[0].motion.acceleration_mps2.y(), -2.0);
}

TEST(LoadScenario, MissingKeyNamesTheMappingItBelongsTo) {
  expectError(replaced(kGood, "  c_r: 0.01\n", ""), 5, "avoidance", "c_r");
}

TEST(LoadScenario, UnknownKeyIsAnError) {
  expectError(replaced(kGood, "  mode: auto\n", "  mode: auto\n  r_saf_m: 3\n"), 9, "avoidance.r_saf_m", "unknown");
}

TEST(LoadScenario, MistypedValueIsAnError) {
  expectError(replaced(kGood, "r_safe_m: 556", "r_safe_m: five hundred"), 6, "avoidance.r_safe_m", "number");
  expectError(replaced(kGood, "position_m: [-983.1, 0, 50]", "position_m: [-983.1, 0]"), 11, "ownship.position_m",
              "3");
}

TEST(LoadScenario, NonFiniteValueIsAnError) {
  expectError(replaced(kGood, "c_r: 0.01", "c_r: .nan"), 7, "avoidance.c_r", "finite");
  expectError(replaced(kGood, "velocity_mps: [0, -51.5, 5]", "velocity_mps: [0, .inf, 5]"), 17,
              "intruders[0].velocity_mps[1]", "finite");
}

TEST(LoadScenario, OutOfRangeValueIsAnError) {
  expectError(replaced(kGood, "r_safe_m: 556", "r_safe_m: -556"), 6, "avoidance.r_safe_m", "> 0");
  expectError(replaced(kGood, "mode: auto", "mode: sideways"), 8, "avoidance.mode", "sideways");
  expectError(replaced(kGood, "mode: auto", "mode: auto\n  tangency_tolerance_m: -1.0e-6"), 9,
              "avoidance.tangency_tolerance_m", ">= 0");
  expectError(replaced(kGood, "dt_s: 0.01", "dt_s: 0.3"), 3, "dt_s", "whole number");
  expectError(replaced(kGood, "velocity_mps: [0, 51.5, 5]", "velocity_mps: [0, 5, 0]"), 12, "ownship.velocity_mps",
              "speed");
}

TEST(LoadScenario, SyntaxErrorNamesTheLine) {
  expectError(replaced(kGood, "  mode: auto\n", "  mode: [auto\n"), 9, "syntax", "");
}

TEST(LoadScenario, MissingFileIsAnError) {
  EXPECT_THROW(loadScenario("/nonexistent/deconflict.yaml"), ScenarioError);
}

TEST(LoadScenario, UnknownStrategyNamesItsLine) {
  expectError("strategy: zigzag\n" + kGood, 1, "strategy", "zigzag");
}

TEST(LoadScenario, StrategyFlagsMayBeTrueOrFalse) {
  const LoadedScenario s =
      loadScenario(writeFile("flags.yaml", kGood + "strategy_params:\n  mvp: {heading_only: true, lookahead_s: 200}\n"));
  const auto& mvp = s.scenario.strategy_params.at("mvp");
  EXPECT_EQ(std::get<bool>(mvp.at("heading_only")), true);
  EXPECT_EQ(std::get<double>(mvp.at("lookahead_s")), 200.0);
  // A flag where a number belongs is refused at its line, by the strategy's rule.
  expectError(kGood + "strategy_params:\n  orca:\n    time_horizon_s: true\n", 21, "strategy_params.orca",
              "time_horizon_s = true must be a number");
}

// A word is a choice (right_of_way); es and es-robust take it, a number's key refuses it, a bad word is named.
TEST(LoadScenario, StrategyChoicesAreWords) {
  const LoadedScenario s = loadScenario(writeFile(
      "words.yaml", kGood + "strategy_params:\n  es-robust: {right_of_way: rules-of-the-air}\n  es: {right_of_way: \"id\"}\n"));
  EXPECT_EQ(std::get<std::string>(s.scenario.strategy_params.at("es-robust").at("right_of_way")), "rules-of-the-air");
  EXPECT_EQ(std::get<std::string>(s.scenario.strategy_params.at("es").at("right_of_way")), "id");
  expectError(kGood + "strategy_params:\n  orca:\n    time_horizon_s: soon\n", 21, "strategy_params.orca",
              "time_horizon_s = soon must be a number");
  expectError(kGood + "strategy_params:\n  es-robust:\n    right_of_way: 2\n", 21, "strategy_params.es-robust",
              "right_of_way = 2 must be none, rules-of-the-air or id");
}

TEST(LoadScenario, ValuesPastTheirBoundsNameTheKeyAndTheBound) {
  expectError(replaced(kGood, "velocity_mps: [0, 51.5, 5]", "velocity_mps: [0, 1e300, 5]"), 12, "ownship.velocity_mps",
              "speed 1e+300 m/s exceeds the bound 1000 m/s");
  expectError(replaced(kGood, "position_m: [0, 3165.6, 50]", "position_m: [1e12, 3165.6, 50]"), 16,
              "intruders[0].position_m", "distance from the origin 1e+12 m exceeds the bound 1e+07 m");
  expectError(replaced(kGood, "r_safe_m: 556", "r_safe_m: 1e9"), 6, "avoidance.r_safe_m",
              "r_safe 1e+09 m exceeds the bound 1e+05 m");
  expectError(replaced(kGood, "duration_s: 100", "duration_s: 1e7"), 2, "duration_s",
              "duration 1e+07 s exceeds the bound 1e+06 s");
  expectError(replaced(kGood, "acceleration_mps2: [0, -2, 0]", "acceleration_mps2: [0, -2e3, 0]"), 18,
              "intruders[0].acceleration_mps2", "acceleration 2000 m/s^2 exceeds the bound 100 m/s^2");
}

// Found by fuzz target scenario_yaml: a description holding a byte that is not UTF-8 was loaded, and writing
// summary.json then threw (nlohmann's type_error 316). The reader refuses it at its line.
TEST(LoadScenario, TextThatIsNotUtf8IsRefusedAtItsLine) {
  expectError(replaced(kGood, "duration_s: 100", "description: \"head-\x94n\"\nduration_s: 100"), 2, "description",
              "expected UTF-8 text, got bytes that are not");
}

}  // namespace
}  // namespace deconflict::io

namespace deconflict::io {
namespace {

const std::string kAircraft = R"(name: three
duration_s: 60
dt_s: 0.5
t_sam_s: 1
strategy: es
avoidance:
  r_safe_m: 150
  c_r: 0.01
traffic:
  conflict_range_m: 3000
  max_neighbours: 6
aircraft:
  - id: a
    position_m: [0, 0, 100]
    velocity_mps: [50, 0, 0]
    waypoints_m: [[2000, 0, 100], [2000, 2000, 150]]
    speed_mps: 55
    arrival_radius_m: 80
    strategy: es-robust
    limits:
      speed_max_mps: 60
  - id: b
    position_m: [2000, 0, 100]
    velocity_mps: [-50, 0, 0]
  - id: c
    scripted: true
    position_m: [1000, -3000, 100]
    velocity_mps: [0, 45, 0]
    acceleration_mps2: [0, 1, 0]
)";

TEST(LoadScenario, AircraftListOfEquippedAndScriptedAircraft) {
  const LoadedScenario l = loadScenarioText(kAircraft, "three.yaml");
  const sim::Scenario& s = l.scenario;
  ASSERT_EQ(s.aircraft.size(), 3u);
  EXPECT_EQ(s.equippedCount(), 2u);
  EXPECT_EQ(s.traffic.conflict_range_m, 3000.0);
  EXPECT_EQ(s.traffic.max_neighbours, 6u);
  const sim::AircraftSpec& a = s.aircraft[0];
  EXPECT_EQ(a.strategy, "es-robust");
  EXPECT_EQ(a.limits.speed_max_mps, 60.0);
  EXPECT_EQ(s.aircraft[1].limits.speed_max_mps, model::FixedWingLimits{}.speed_max_mps);
  EXPECT_EQ(a.arrival_radius_m, 80.0);
  // The route: 2000 m east at 55 m/s, then north and up.
  const core::PlannedPath plan = a.plan();
  ASSERT_TRUE(plan.isRoute());
  EXPECT_NEAR((plan.at(1000.0 / 55.0).position_m - Vec3(1000, 0, 100)).norm(), 0.0, 1e-9);
  EXPECT_EQ(plan.routeEnd(), Vec3(2000, 2000, 150));
  EXPECT_NEAR(plan.routeDuration(), (2000.0 + std::hypot(2000.0, 50.0)) / 55.0, 1e-9);
  // The ownship is the first equipped aircraft, the intruders the scripted ones.
  EXPECT_EQ(s.ownship.id, "a");
  ASSERT_EQ(s.intruders.size(), 1u);
  EXPECT_EQ(s.intruders[0].id, "c");
  EXPECT_EQ(s.intruders[0].motion.acceleration_mps2, Vec3(0, 1, 0));
  EXPECT_TRUE(s.aircraft[2].scripted);
}

TEST(LoadScenario, AircraftListWithOneEquippedAircraftIsTheOwnshipFlight) {
  const std::string one = replaced(replaced(kGood, "ownship:\n  id: a\n", "aircraft:\n  - id: a\n"),
                                   "intruders:\n  - id: b\n", "  - id: b\n    scripted: true\n");
  const std::string indented = replaced(replaced(replaced(one, "  position_m: [-983.1", "    position_m: [-983.1"),
                                                 "  velocity_mps: [0, 51.5", "    velocity_mps: [0, 51.5"),
                                        "  heading_rate_rad_s: -0.0523", "    heading_rate_rad_s: -0.0523");
  const sim::Scenario listed = loadScenarioText(indented, "one.yaml").scenario;
  const sim::Scenario classic = loadScenarioText(kGood, "good.yaml").scenario;
  EXPECT_EQ(listed.equippedCount(), 1u);
  EXPECT_EQ(listed.ownship.position_m, classic.ownship.position_m);
  EXPECT_EQ(listed.ownship.velocity_mps, classic.ownship.velocity_mps);
  EXPECT_EQ(listed.ownship.heading_rate_rad_s, classic.ownship.heading_rate_rad_s);
  ASSERT_EQ(listed.intruders.size(), 1u);
  EXPECT_EQ(listed.intruders[0].motion.position_m, classic.intruders[0].motion.position_m);
  EXPECT_EQ(listed.intruders[0].motion.acceleration_mps2, classic.intruders[0].motion.acceleration_mps2);
}

TEST(LoadScenario, AircraftListErrorsNameFileLineAndKey) {
  expectError(replaced(kAircraft, "    speed_mps: 55\n", "    speed_mps: 55\n    sped: 3\n"), 18, "aircraft[0].sped",
              "unknown key");
  expectError(replaced(kAircraft, "  - id: b\n", "  - id: a\n"), 22, "aircraft[1].id", "already used");
  expectError(replaced(kAircraft, "[[2000, 0, 100], [2000, 2000, 150]]", "[[2000, 0, 100], [2000, 0, 100]]"), 16,
              "aircraft[0].waypoints_m[1]", "repeats waypoints_m[0]");
  expectError(replaced(kAircraft, "    velocity_mps: [-50, 0, 0]\n", "    velocity_mps: [-50, 0, 0]\n    speed_mps: 50\n"),
              25, "aircraft[1].speed_mps", "give waypoints_m too");
  expectError(replaced(kAircraft, "    speed_mps: 55\n", "    speed_mps: 75\n"), 17, "aircraft[0].speed_mps",
              "[speed_min_mps, speed_max_mps] = [40, 60]");
  expectError(replaced(kAircraft, "strategy: es-robust", "strategy: esr"), 19, "aircraft[0].strategy",
              "unknown strategy 'esr'");
  expectError(replaced(kAircraft, "strategy: es\n", "strategy: clairvoyant\n"), 12, "aircraft",
              "clairvoyant cannot fly 2 equipped aircraft");
  expectError(replaced(kAircraft, "traffic:\n", "ownship:\n  id: z\ntraffic:\n"), 9, "ownship",
              "cannot be given with an aircraft: list");
  expectError(replaced(kAircraft, "    scripted: true\n", "    scripted: true\n    waypoints_m: [[0, 0, 0]]\n"), 27,
              "aircraft[2].waypoints_m", "unknown key");
  expectError(replaced(kAircraft, "  max_neighbours: 6\n", "  max_neighbours: -1\n"), 11, "traffic.max_neighbours",
              "");
}

// A speed at a limit, written with 6 decimals (as the swarm's scenario.yaml does: `swarm circle --speed-mps 40`),
// reads back a few 1e-7 m/s off the limit; it is the limit, and loads. A millimetre per second off is outside.
TEST(LoadScenario, ASpeedAtALimitWrittenToSixDecimalsLoads) {
  const std::string at_floor = replaced(kAircraft, "    velocity_mps: [-50, 0, 0]\n", "    velocity_mps: [-28.284271, -28.284271, 0.000000]\n");
  const LoadedScenario l = loadScenarioText(at_floor, "floor.yaml");
  // Loaded on the limit, in the direction written: the scenario's own check passes.
  const Vec3 v = l.scenario.aircraft[1].own.velocity_mps;
  EXPECT_GE(v.norm(), 40.0);
  EXPECT_NEAR(v.norm(), 40.0, 1e-12);
  EXPECT_NEAR(v.x(), v.y(), 1e-12);
  EXPECT_NO_THROW(l.scenario.validate());
  // The first aircraft, the ownship's slot that sim::Scenario::validate checks against the envelope: a speed just
  // below the floor, as `swarm sphere --agents 48 --speed-mps 40` wrote it (its flight stopped with
  // "|ownship.velocity_mps| = 39.999999783919527 must be within [...]"), and one just above its ceiling of 60 m/s.
  for (const char* written : {"    velocity_mps: [39.999999, 0.000000, -0.130000]\n", "    velocity_mps: [60.0000009, 0, 0]\n"}) {
    const LoadedScenario first = loadScenarioText(replaced(kAircraft, "    velocity_mps: [50, 0, 0]\n", written), "first.yaml");
    const double speed = first.scenario.aircraft[0].own.velocity_mps.norm();
    EXPECT_TRUE(speed >= 40.0 && speed <= 60.0) << written << " loads at " << speed;
    EXPECT_NO_THROW(first.scenario.validate()) << written;
  }
  expectError(replaced(kAircraft, "    velocity_mps: [-50, 0, 0]\n", "    velocity_mps: [-39.999, 0, 0]\n"), 24,
              "aircraft[1].velocity_mps", "speed 39.999 m/s is outside [speed_min_mps, speed_max_mps] = [40, 110]");
  expectError(replaced(kAircraft, "    velocity_mps: [-50, 0, 0]\n", "    velocity_mps: [-110.001, 0, 0]\n"), 24,
              "aircraft[1].velocity_mps", "speed 110.001 m/s is outside");
}

// ---- well_clear: and alerting: ----

TEST(LoadScenario, WellClearBlockChoosesTheVolumeWithDo365sDefaults) {
  const fs::path p = writeFile("well_clear_do365.yaml", kGood + "well_clear:\n  volume: do365\n  tthr_s: 30\n"
                                                          "  nmac: {dthr_m: 160, zthr_m: 35}\n");
  const sim::Scenario s = loadScenario(p).scenario;
  core::WellClearVolume expected = core::WellClearVolume::do365();
  expected.tthr_s = 30.0;
  EXPECT_EQ(s.well_clear, expected);
  EXPECT_EQ(s.nmac, core::WellClearVolume::cylinder(160, 35));
  const fs::path q = writeFile("well_clear_noncoop.yaml", kGood + "well_clear:\n  volume: do365\n  noncooperative: true\n");
  EXPECT_EQ(loadScenario(q).scenario.well_clear, core::WellClearVolume::do365NonCooperative());
  const fs::path c = writeFile("well_clear_cyl.yaml", kGood + "well_clear: {volume: cylinder, dthr_m: 900, zthr_m: 150}\n");
  EXPECT_EQ(loadScenario(c).scenario.separationVolume(), core::WellClearVolume::cylinder(900, 150));
  // Without the block: r_safe's sphere.
  EXPECT_EQ(loadScenario(writeFile("well_clear_none.yaml", kGood)).scenario.separationVolume(),
            core::WellClearVolume::sphere(556));
}

TEST(LoadScenario, WellClearBadKeysAndValuesNameTheirLine) {
  expectError(kGood + "well_clear:\n  volume: torus\n", 21, "well_clear.volume", "\"torus\" is not one of sphere | cylinder | do365");
  expectError(kGood + "well_clear:\n  dthr_m: 3\n", 20, "well_clear", "missing required key 'volume'");
  expectError(kGood + "well_clear:\n  volume: cylinder\n  dthr_m: 900\n", 20, "well_clear", "missing required key 'zthr_m'");
  expectError(kGood + "well_clear:\n  volume: cylinder\n  dthr_m: 900\n  zthr_m: 150\n  tthr_s: 3\n", 24,
              "well_clear.tthr_s", "not a parameter of volume cylinder");
  expectError(kGood + "well_clear:\n  volume: sphere\n  radius_m: 3\n", 22, "well_clear.radius_m",
              "not a parameter of volume sphere (its radius is avoidance.r_safe_m)");
  expectError(kGood + "well_clear:\n  volume: do365\n  dmod_m: -5\n", 22, "well_clear.dmod_m", "must be > 0, got -5");
  expectError(kGood + "well_clear:\n  volume: do365\n  tau_s: 5\n", 22, "well_clear.tau_s", "unknown key");
  expectError(kGood + "well_clear:\n  volume: do365\n  nmac: {dthr_m: 150}\n", 22, "well_clear.nmac", "missing required key 'zthr_m'");
}

TEST(LoadScenario, AlertingBlockReplacesTheLevels) {
  const fs::path p = writeFile("alerting_levels.yaml", kGood + R"(alerting:
  lookahead_s: 120
  hysteresis_s: 2
  persistence_s: 0
  m: 1
  n: 1
  levels:
    - {volume: cylinder, dthr_m: 2000, zthr_m: 300, alerting_time_s: 60, early_alerting_time_s: 80}
    - {volume: do365, alerting_time_s: 30}
)");
  const core::AlertingParams a = loadScenario(p).scenario.alerting;
  EXPECT_EQ(a.level_count, 2);
  EXPECT_EQ(a.levels[0].volume, core::WellClearVolume::cylinder(2000, 300));
  EXPECT_EQ(a.levels[0].early_alerting_time_s, 80.0);
  EXPECT_EQ(a.levels[1].volume, core::WellClearVolume::do365());
  EXPECT_EQ(a.levels[1].early_alerting_time_s, 30.0);  // unset: the alerting time
  EXPECT_EQ(a.lookahead_s, 120.0);
  EXPECT_EQ(a.m, 1);
  const fs::path u = writeFile("alerting_unlimited.yaml", kGood + "alerting: {lookahead_s: 0}\n");
  EXPECT_TRUE(std::isinf(loadScenario(u).scenario.alerting.lookahead_s));
}

TEST(LoadScenario, AlertingBadKeysAndValuesNameTheirLine) {
  expectError(kGood + "alerting:\n  m: 5\n  n: 4\n", 21, "alerting.m", "m = 5 must be <= n = 4");
  expectError(kGood + "alerting:\n  n: 40\n", 21, "alerting.n", "must be in [1, 16], got 40");
  expectError(kGood + "alerting:\n  levels: []\n", 21, "alerting.levels", "expected 1 to 3 levels, got 0");
  expectError(kGood + "alerting:\n  levels:\n    - {volume: do365, alerting_time_s: 30, early_alerting_time_s: 20}\n", 22,
              "alerting.levels.[0].early_alerting_time_s", "must be >= alerting_time_s = 30, got 20");
  expectError(kGood + "alerting:\n  levels:\n    - {volume: do365}\n", 22, "alerting.levels.[0]",
              "missing required key 'alerting_time_s'");
  expectError(kGood + "alerting:\n  hysteresis_s: -1\n", 21, "alerting.hysteresis_s", "must be >= 0, got -1");
}

TEST(LoadEncounterModel, WellClearAlertingAndLookaheadReachEveryEncounter) {
  const fs::path p = writeFile("model_well_clear.yaml", "name: m\nlookahead_s: 55\nwell_clear: {volume: do365}\n"
                                                         "alerting: {m: 1, n: 1}\n");
  const encounters::EncounterModel m = loadEncounterModel(p);
  const sim::Scenario s = encounters::generateEncounter(m, 1, 0).scenario;
  EXPECT_EQ(s.well_clear, core::WellClearVolume::do365());
  EXPECT_EQ(s.guidance.avoidance.lookahead_s, 55.0);
  EXPECT_EQ(s.alerting.m, 1);
  EXPECT_TRUE(encounterModelJson(m).contains("well_clear"));
  // The defaults write nothing new: every existing sweep keeps its bytes.
  const nlohmann::ordered_json d = encounterModelJson(loadEncounterModel(writeFile("model_plain.yaml", "name: m\n")));
  EXPECT_FALSE(d.contains("well_clear") || d.contains("alerting") || d.contains("lookahead_s"));
}

}  // namespace
}  // namespace deconflict::io

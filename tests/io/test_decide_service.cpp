// The JSON-lines decision service: exact tangency on random 3-D states, honest statuses, an error per bad line.
#include <deconflict/io/decide.hpp>

#include <deconflict/core/geometry.hpp>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <random>

namespace deconflict::io {
namespace {

using nlohmann::json;

json line(const json& in, int n = 1) { return json::parse(decideLine(in.dump(), n)); }

TEST(DecideService, AnswersTheAlertLevelPerIntruderAndOverall) {
  // Own east at 50 m/s at 1000 m. "warn": co-altitude head-on, DO-365 entry within 25 s; "over": the same 500 ft
  // above (only the preventive volume, 700 ft, sees it); "far": 40 km away, nothing within the alerting times.
  const json in = {{"ownship", {{"position_m", {0, 0, 1000}}, {"velocity_mps", {50, 0, 0}}}},
                   {"intruders",
                    {{{"id", "warn"}, {"position_m", {5000, 0, 1000}}, {"velocity_mps", {-50, 0, 0}}},
                     {{"id", "over"}, {"position_m", {5000, 100, 1152.4}}, {"velocity_mps", {-50, 0, 0}}},
                     {{"id", "far"}, {"position_m", {40000, 0, 1000}}, {"velocity_mps", {-50, 0, 0}}}}}};
  const json out = line(in);
  ASSERT_FALSE(out.contains("error")) << out.dump();
  EXPECT_EQ(out["intruders"][0]["alert_level"], 3);
  EXPECT_EQ(out["intruders"][1]["alert_level"], 1);
  EXPECT_EQ(out["intruders"][2]["alert_level"], 0);
  EXPECT_EQ(out["alert_level"], 3);
  // Every field of before is still there.
  for (const char* key : {"conflict", "alert_threshold_m", "intruders", "priority", "most_urgent", "command"})
    EXPECT_TRUE(out.contains(key)) << key;
}

TEST(DecideService, ParamsWellClearAndAlertingAreReadAsTheScenarioBlocks) {
  json in = {{"ownship", {{"position_m", {0, 0, 1000}}, {"velocity_mps", {50, 0, 0}}}},
             {"intruders", {{{"id", "over"}, {"position_m", {2000, 100, 1152.4}}, {"velocity_mps", {-50, 0, 0}}}}}};
  // Without the blocks nothing new is answered.
  json out = line(in);
  EXPECT_FALSE(out.contains("well_clear"));
  EXPECT_FALSE(out["intruders"][0].contains("well_clear_ratio"));
  // 500 ft above, 2 km ahead: outside DO-365's 450 ft, its ratio 500 / 450 (the horizontal one, r / D, is 0.69); a
  // one-level alerter on a 1000 ft cylinder alerts.
  in["params"] = {{"well_clear", {{"volume", "do365"}}},
                  {"alerting", {{"levels", {{{"volume", "cylinder"}, {"dthr_m", 2000}, {"zthr_m", 304.8}, {"alerting_time_s", 60}}}}}}};
  out = line(in);
  ASSERT_FALSE(out.contains("error")) << out.dump();
  EXPECT_EQ(out["well_clear"]["volume"], "do365");
  EXPECT_NEAR(out["intruders"][0]["well_clear_ratio"].get<double>(), 500.0 / 450.0, 1e-9);
  EXPECT_EQ(out["intruders"][0]["well_clear_violated"], false);
  EXPECT_EQ(out["alert_level"], 1);
  const auto error = [&](const json& params) {
    json bad = in;
    bad["params"] = params;
    return line(bad, 7)["error"].get<std::string>();
  };
  EXPECT_EQ(error({{"well_clear", {{"volume", "torus"}}}}),
            "line 7: params.well_clear.volume: \"torus\" is not one of sphere | cylinder | do365");
  EXPECT_EQ(error({{"well_clear", {{"volume", "cylinder"}, {"dthr_m", 900}}}}),
            "line 7: params.well_clear: missing required key 'zthr_m'");
  EXPECT_EQ(error({{"well_clear", 5}}), "line 7: params.well_clear: expected an object, got a number");
  EXPECT_EQ(error({{"alerting", {{"m", 3}, {"n", 2}}}}), "line 7: params.alerting.m: m = 3 must be <= n = 2");
  EXPECT_EQ(error({{"alerting", {{"hysteresis_s", -1}}}}), "line 7: params.alerting.hysteresis_s: must be >= 0, got -1");
}

TEST(DecideService, RandomStatesAreExactlyTangent) {
  std::mt19937_64 rng(21);
  auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  int ok = 0;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 va = velocityFrom(u(30, 100), u(-kPi, kPi), u(-0.3, 0.3));
    const Vec3 pb{u(-8000, 8000), u(-8000, 8000), u(-1500, 1500)};
    if (pb.norm() < 1500) continue;
    const Vec3 aim{u(-400, 400), u(-400, 400), u(-200, 200)};
    const Vec3 vb = va + u(20, 150) * (aim - pb).normalized();
    const json in = {{"ownship", {{"position_m", {0, 0, 0}}, {"velocity_mps", {va.x(), va.y(), va.z()}}}},
                     {"intruders", {{{"id", "b"}, {"position_m", {pb.x(), pb.y(), pb.z()}},
                                     {"velocity_mps", {vb.x(), vb.y(), vb.z()}}}}}};
    const json out = line(in, i + 1);
    ASSERT_FALSE(out.contains("error")) << out.dump();
    if (!out["conflict"].get<bool>() || out["command"]["status"] != "ok") continue;
    ++ok;
    const Vec3 v = velocityFrom(va.norm(), out["command"]["heading_rad"].get<double>(),
                                out["command"]["elevation_rad"].get<double>());
    const core::ClosestApproach ca = core::closestApproach(pb, vb - v);
    ASSERT_NEAR(ca.miss_m, 556 * 1.01, 1e-6) << in.dump();
  }
  EXPECT_GT(ok, 5000);
}

TEST(DecideService, ReportsEveryIntruderAndThePriority) {
  const json in = {{"ownship", {{"position_m", {0, 0, 0}}, {"velocity_mps", {50, 0, 0}}}},
                   {"intruders",
                    {{{"id", "far"}, {"position_m", {8000, 10, 0}}, {"velocity_mps", {-50, 0, 0}}},
                     {{"id", "near"}, {"position_m", {4000, -10, 0}}, {"velocity_mps", {-50, 0, 0}}}}},
                   {"params", {{"r_safe_m", 300}, {"c_r", 0.0}, {"mode", "horizontal"}}}};
  const json out = line(in);
  EXPECT_TRUE(out["conflict"].get<bool>());
  EXPECT_EQ(out["priority"], json({"near", "far"}));
  EXPECT_EQ(out["intruders"].size(), 2u);
  EXPECT_NEAR(out["intruders"][1]["tau_s"].get<double>(), 40.0, 1e-9);
  EXPECT_EQ(out["command"]["mode"], "horizontal");
}

TEST(DecideService, NoConflictAndInsideAreStatuses) {
  json in = {{"ownship", {{"position_m", {0, 0, 0}}, {"velocity_mps", {50, 0, 0}}}},
             {"intruders", {{{"id", "b"}, {"position_m", {-3000, 0, 0}}, {"velocity_mps", {-50, 0, 0}}}}}};
  json out = line(in);
  EXPECT_FALSE(out["conflict"].get<bool>());
  EXPECT_EQ(out["command"]["mode"], "none");
  in["intruders"][0]["position_m"] = {100, 0, 0};
  out = line(in);
  EXPECT_EQ(out["command"]["status"], "inside");
}

TEST(DecideService, BadLinesAnswerWithTheLineAndField) {
  const auto error = [](const std::string& l, int n) { return json::parse(decideLine(l, n))["error"].get<std::string>(); };
  // Every line is answered, a blank one too, so that the n-th answer is the n-th request's (once: no answer).
  EXPECT_EQ(error("", 3), "line 3: json: blank line, expected an object (every line is answered)");
  EXPECT_EQ(error("  \r", 3), "line 3: json: blank line, expected an object (every line is answered)");
  EXPECT_EQ(error("{", 4).rfind("line 4: json:", 0), 0u);
  EXPECT_EQ(error(R"({"intruders":[]})", 5).rfind("line 5: ownship", 0), 0u);
  EXPECT_EQ(error(R"({"ownship":{"position_m":[0,0,"x"],"velocity_mps":[50,0,0]},"intruders":[]})", 6)
                .rfind("line 6: ownship.position_m", 0),
            0u);
  EXPECT_EQ(error(R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[0,0,0]},"intruders":[]})", 7)
                .rfind("line 7: ownship.velocity_mps", 0),
            0u);
  EXPECT_EQ(error(R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[],"params":{"c_r":-1}})", 8)
                .rfind("line 8: params.c_r", 0),
            0u);
  EXPECT_EQ(error(R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[{"id":"b",
                  "position_m":[1e400,0,0],"velocity_mps":[0,0,0]}]})",
                  9)
                .rfind("line 9: ", 0),
            0u);
  EXPECT_EQ(error(R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[],
                  "params":{"tangency_tolerance_m":-1e-6}})",
                  10)
                .rfind("line 10: params.tangency_tolerance_m", 0),
            0u);
}

}  // namespace
}  // namespace deconflict::io

// ---- the stateful es-robust session -------------------------------------------------------------------------------

namespace deconflict::io {
namespace {

// An ownship at 50 m/s along +x and, by id, intruders whose states at time t the caller gives.
json robustLine(double t, const json& intruders) {
  return {{"t_s", t},
          {"ownship", {{"position_m", {50.0 * t, 0.0, 0.0}}, {"velocity_mps", {50.0, 0.0, 0.0}}}},
          {"intruders", intruders}};
}

json turningIntruder(double t, const char* id, double rate_rad_s) {
  // A helix of 60 m/s horizontal speed about (2500, 500), starting towards -x.
  const double g = kPi + rate_rad_s * t;
  const Vec3 c(2500.0, 500.0 + 60.0 / rate_rad_s, 0.0);
  const Vec3 p = c + (60.0 / rate_rad_s) * Vec3(std::sin(g - kPi), -std::cos(g - kPi), 0.0);
  return {{"id", id}, {"position_m", {p.x(), p.y(), p.z()}}, {"velocity_mps", {60.0 * std::cos(g), 60.0 * std::sin(g), 0.0}}};
}

json sessionLine(RobustDecideSession& s, const json& in, int n) { return json::parse(s.line(in.dump(), n)); }

TEST(RobustDecideSession, TracksPersistAcrossLinesAndEstimateTheTurn) {
  RobustDecideSession s;
  const double rate = degToRad(4.0);
  json out;
  for (int k = 0; k < 3; ++k) out = sessionLine(s, robustLine(k, json::array({turningIntruder(k, "b7", rate)})), k + 1);
  ASSERT_FALSE(out.contains("error")) << out.dump();
  ASSERT_EQ(out["tracks"].size(), 1u);
  EXPECT_EQ(out["tracks"][0]["id"], "b7");
  EXPECT_EQ(out["tracks"][0]["reports"], 3);
  EXPECT_NEAR(out["tracks"][0]["turn_rate_rad_s"].get<double>(), rate, 1e-6);
  EXPECT_GT(out["tracks"][0]["model_weights"]["ct"].get<double>(), 0.9);
  for (const char* key : {"heading_rad", "elevation_rad", "speed_mps", "mode", "status", "velocity_mps"}) {
    EXPECT_TRUE(out["command"].contains(key)) << key;
  }
  EXPECT_TRUE(out.contains("phase"));
}

TEST(RobustDecideSession, TimeGoingBackwardsOrRepeatingIsAnErrorAndChangesNothing) {
  RobustDecideSession s;
  const json b = json::array({{{"id", "b"}, {"position_m", {3000, 50, 0}}, {"velocity_mps", {-50, 0, 0}}}});
  const json first = sessionLine(s, robustLine(10.0, b), 1);
  ASSERT_FALSE(first.contains("error")) << first.dump();
  for (double t : {10.0, 9.0}) {
    const json bad = sessionLine(s, robustLine(t, b), 2);
    ASSERT_TRUE(bad.contains("error"));
    EXPECT_NE(bad["error"].get<std::string>().find("line 2: t_s: must be after the previous line's t_s = 10"),
              std::string::npos)
        << bad.dump();
  }
  // The track saw one report: the bad lines did not touch it.
  const json next = sessionLine(s, robustLine(11.0, b), 3);
  EXPECT_EQ(next["tracks"][0]["reports"], 2);
}

TEST(RobustDecideSession, LateIntruderStartsATrackAndASilentOneIsDropped) {
  RobustDecideSession s;
  const json a = {{"id", "early"}, {"position_m", {4000, 900, 0}}, {"velocity_mps", {-50, 0, 0}}};
  const json late = {{"id", "late"}, {"position_m", {-2000, 3000, 0}}, {"velocity_mps", {10, -40, 0}}};
  sessionLine(s, robustLine(0, json::array({a})), 1);
  json out = sessionLine(s, robustLine(1, json::array({a, late})), 2);
  ASSERT_EQ(out["tracks"].size(), 2u);
  EXPECT_EQ(out["tracks"][1]["id"], "late");
  EXPECT_EQ(out["tracks"][1]["reports"], 1);
  // "early" stops reporting; after the tracker's 5 s of silence its track is gone.
  for (int k = 2; k <= 7; ++k) out = sessionLine(s, robustLine(k, json::array({late})), k + 1);
  ASSERT_EQ(out["tracks"].size(), 1u);
  EXPECT_EQ(out["tracks"][0]["id"], "late");
  // And it may come back: a new track, one report.
  out = sessionLine(s, robustLine(8, json::array({late, a})), 9);
  EXPECT_EQ(out["tracks"][1]["id"], "early");
  EXPECT_EQ(out["tracks"][1]["reports"], 1);
}

TEST(RobustDecideSession, BadLinesNameTheirField) {
  RobustDecideSession s;
  auto error = [&](const json& in) { return sessionLine(s, in, 4)["error"].get<std::string>(); };
  json in = robustLine(0, json::array());
  in.erase("t_s");
  EXPECT_EQ(error(in), "line 4: t_s: missing (a stateful session needs the time of every line)");
  in = robustLine(0, json::array({{{"id", "b"}, {"position_m", {1, 2, 3}}, {"velocity_mps", {1, 2, 3}}},
                                  {{"id", "b"}, {"position_m", {4, 5, 6}}, {"velocity_mps", {1, 2, 3}}}}));
  EXPECT_EQ(error(in), "line 4: intruders[1].id: \"b\" appears twice");
  EXPECT_EQ(json::parse(s.line("", 5))["error"], "line 5: json: blank line, expected an object (every line is answered)");
  EXPECT_NE(s.line("{nope", 6).find("line 6: json: not valid JSON"), std::string::npos);
  // The session opens with the first good line's params; a later line may not change them.
  in = robustLine(0, json::array());
  in["params"] = {{"r_safe_m", 400}};
  EXPECT_FALSE(sessionLine(s, in, 7).contains("error"));
  in = robustLine(1, json::array());
  in["params"] = {{"r_safe_m", 500}};
  EXPECT_EQ(error(in), "line 4: params: cannot change within a session (the first line's hold)");
  in["params"] = {{"r_safe_m", 400}};
  EXPECT_FALSE(sessionLine(s, in, 8).contains("error"));
}

TEST(DecideService, ValuesPastTheirBoundsAreRefusedNamingFieldAndBound) {
  const auto error = [](const std::string& l) { return json::parse(decideLine(l, 3))["error"].get<std::string>(); };
  // Once answered as if a velocity of 1e300 m/s were real.
  EXPECT_EQ(error(R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[1e300,0,0]},"intruders":[]})"),
            "line 3: ownship.velocity_mps: speed 1e+300 m/s exceeds the bound 1000 m/s");
  EXPECT_EQ(error(R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[{"id":"b",
                  "position_m":[1e12,0,0],"velocity_mps":[-50,0,0]}]})"),
            "line 3: intruders[0].position_m: distance from the origin 1e+12 m exceeds the bound 1e+07 m");
  EXPECT_EQ(error(R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[],"params":{"r_safe_m":1e9}})"),
            "line 3: params.r_safe_m: r_safe 1e+09 m exceeds the bound 1e+05 m");
  EXPECT_EQ(error(R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[],"params":{"c_r":20}})"),
            "line 3: params.c_r: c_r 20 exceeds the bound 10");
  RobustDecideSession s;
  EXPECT_EQ(json::parse(s.line(R"({"t_s":1e11,"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[]})", 4))
                ["error"],
            "line 4: t_s: time 1e+11 s exceeds the bound 1e+10 s");
}

// Once answered with "priority":["b","b"]: ids name the intruders in the answer, so each may appear once (as in a
// scenario file, and as the es-robust session already required).
TEST(DecideService, DuplicateIntruderIdsAreRefused) {
  const json b = {{"id", "b"}, {"position_m", {3000, 50, 0}}, {"velocity_mps", {-50, 0, 0}}};
  json c = b;
  c["id"] = "c";
  const json in = {{"ownship", {{"position_m", {0, 0, 0}}, {"velocity_mps", {50, 0, 0}}}},
                   {"intruders", json::array({b, c, b})}};
  EXPECT_EQ(line(in, 2)["error"], "line 2: intruders[2].id: \"b\" appears twice");
}

// Once "decide: [json.exception.out_of_range.406] number overflow parsing '1e400'": a literal beyond a double's
// range is named by its field, wherever it sits.
TEST(DecideService, NumberBeyondADoubleNamesItsField) {
  const auto error = [](const std::string& l) { return json::parse(decideLine(l, 3))["error"].get<std::string>(); };
  EXPECT_EQ(error(R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[{"id":"b",
                  "position_m":[3000,1e400,0],"velocity_mps":[-50,0,0]}]})"),
            "line 3: intruders[0].position_m[1]: must be finite, got 1e400 (beyond the range of a double)");
  EXPECT_EQ(error(R"({"params":{"r_safe_m":-1e999},"ownship":{}})"),
            "line 3: params.r_safe_m: must be finite, got -1e999 (beyond the range of a double)");
  EXPECT_EQ(error("1e400"), "line 3: json: must be finite, got 1e400 (beyond the range of a double)");
  EXPECT_EQ(json::parse(RobustDecideSession().line(R"({"t_s":1e400})", 4))["error"],
            "line 4: t_s: must be finite, got 1e400 (beyond the range of a double)");
}

// Once "params: AvoidanceParams: tangency_tolerance_m = 9.9999999999999995e-07 must be finite, >= 0 and below r_safe_m"
// for an r_safe_m of 1e-300, and "params: AvoidanceParams: climb_max_rad = 1.5707963267948966 must lie in [0, pi/2)"
// for a climb_max_deg of 90: the field the line gave, in its unit.
TEST(DecideService, ParamsRulesNameTheFieldTheLineGave) {
  const auto error = [](const std::string& params) {
    return json::parse(decideLine(R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[],"params":)" +
                                      params + "}",
                                  2))["error"]
        .get<std::string>();
  };
  EXPECT_EQ(error(R"({"r_safe_m":1e-300})"), "line 2: params.r_safe_m: must exceed tangency_tolerance_m (1e-06), got 1e-300");
  EXPECT_EQ(error(R"({"r_safe_m":10,"tangency_tolerance_m":10})"),
            "line 2: params.tangency_tolerance_m: must be below r_safe_m (10), got 10");
  EXPECT_EQ(error(R"({"climb_max_deg":90})"), "line 2: params.climb_max_deg: must be in (0, 90), got 90");
  EXPECT_EQ(error(R"({"dive_max_deg":0})"), "line 2: params.dive_max_deg: must be in (0, 90), got 0");
}

// Scenario files give the planned heading rate in rad/s; the session's plan takes it so, or in deg/s (not both).
TEST(RobustDecideSession, PlanTakesTheHeadingRateInRadiansOrDegrees) {
  const json b = json::array({{{"id", "b"}, {"position_m", {3000, 50, 0}}, {"velocity_mps", {-50, 0, 0}}}});
  const auto first = [&](const json& plan) {
    json in = robustLine(0, b);
    in["plan"] = plan;
    return sessionLine(*std::make_unique<RobustDecideSession>(), in, 1);
  };
  const json rad = {{"position_m", {0, 0, 0}}, {"velocity_mps", {50, 0, 0}}, {"heading_rate_rad_s", degToRad(2.0)}};
  const json deg = {{"position_m", {0, 0, 0}}, {"velocity_mps", {50, 0, 0}}, {"heading_rate_deg_s", 2.0}};
  const json straight = {{"position_m", {0, 0, 0}}, {"velocity_mps", {50, 0, 0}}};
  ASSERT_FALSE(first(rad).contains("error")) << first(rad).dump();
  EXPECT_EQ(first(rad).dump(), first(deg).dump());
  EXPECT_NE(first(rad)["return_margin_m"], first(straight)["return_margin_m"]);  // the rate is used, not dropped
  json both = rad;
  both["heading_rate_deg_s"] = 2.0;
  EXPECT_EQ(first(both)["error"], "line 1: plan: heading_rate_rad_s and heading_rate_deg_s both given; give one");
  json fast = straight;
  fast["heading_rate_rad_s"] = 10.0;
  EXPECT_EQ(first(fast)["error"].get<std::string>().rfind("line 1: plan.heading_rate_rad_s: ", 0), 0u) << first(fast);
}

// Found by fuzz targets decide_line and decide_session: a line whose bytes are not UTF-8 made the error line's
// writer throw (nlohmann's type_error 316) out of decideLine and RobustDecideSession::line. The error now says
// where the line broke, the bad bytes written as U+FFFD.
TEST(DecideService, ALineThatIsNotUtf8GetsAnErrorLine) {
  const std::string bad = "{\"ownsh\xb1\xb1ip\":";
  for (const std::string& answer : {decideLine(bad, 5), RobustDecideSession().line(bad, 5)}) {
    const json out = json::parse(answer);
    ASSERT_TRUE(out["error"].is_string()) << answer;
    EXPECT_EQ(out["error"].get<std::string>().rfind("line 5: ", 0), 0u) << answer;
  }
}

}  // namespace
}  // namespace deconflict::io

// The JSON-lines decision service: exact tangency on random 3-D states, honest statuses, an error per bad line.
#include <deconflict/io/decide.hpp>

#include <deconflict/core/geometry.hpp>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <random>

namespace deconflict::io {
namespace {

using nlohmann::json;

json line(const json& in, int n = 1) { return json::parse(decideLine(in.dump(), n)); }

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
  EXPECT_EQ(decideLine("", 3), "");
  EXPECT_EQ(decideLine("   ", 3), "");
  const auto error = [](const std::string& l, int n) { return json::parse(decideLine(l, n))["error"].get<std::string>(); };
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

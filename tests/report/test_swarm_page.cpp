// The swarm page's data (report::swarmPageData) against the run it shows: frames from the trace, conflicts found
// again by brute force, the loss rate ending at summary.json's, arrivals, decimation of a large trace, the density
// study's pooling and onset, and the errors naming file, line and field.
#include <deconflict/io/traffic.hpp>
#include <deconflict/report/swarm_page.hpp>
#include <deconflict/report/sweep_page.hpp>

#include "../apps/cli_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>
#include <array>
#include <string>

namespace deconflict::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::readFile;
using test::scratchDir;
using test::writeFile;

// A dense `flows` swarm without avoidance: pairs lose separation and come within 2 r_safe.
fs::path flownSwarm(const fs::path& dir, const std::string& strategy, double density, std::size_t agents = 40) {
  eval::WorkloadParams p;
  p.agents = agents;
  p.density_per_km3 = density;
  p.duration_s = 90.0;
  io::TrafficRunOptions options;
  options.tool = "deconflict swarm";
  (void)io::runSwarm("flows", p, strategy, dir, options);
  return dir;
}

json summaryAt(const fs::path& dir) { return json::parse(readFile(dir / "summary.json")); }

TEST(SwarmPage, FramesAreTraceSamplesAndConflictsAreEveryPairWithinTwoRSafe) {
  const fs::path dir = flownSwarm(scratchDir() / "none", "none", 30.0);
  ASSERT_EQ(outputKindOf(dir), OutputKind::kTraffic);
  const json summary = summaryAt(dir);
  ASSERT_GT(summary["los_pairs"].get<int>(), 0) << "the workload should make losses";
  const json page = swarmPageData({dir});
  EXPECT_EQ(page["kind"], "swarm");
  const json& a = page["animated"];
  EXPECT_EQ(a["traced"], 40);
  EXPECT_EQ(a["every"], 1);
  const json& frames = a["frames"];
  ASSERT_GE(frames.size(), kMinFrames);
  EXPECT_EQ(frames.front()["t_s"], 0.0);
  EXPECT_DOUBLE_EQ(frames.back()["t_s"].get<double>(), summary["simulated_s"].get<double>());
  // Each frame's positions are the trace's rows at its time, to the metre.
  std::map<std::pair<double, std::string>, std::array<double, 3>> rows;
  std::ifstream trace(dir / "trace.csv");
  std::string line;
  std::getline(trace, line);
  while (std::getline(trace, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    rows[{std::stod(f[0]), f[2]}] = {std::stod(f[4]), std::stod(f[5]), std::stod(f[6])};
  }
  const double r_safe = a["r_safe_m"].get<double>();
  std::map<std::string, double> arrived_at;
  for (std::size_t i = 0; i < a["arrivals"]["id"].size(); ++i)
    if (a["arrivals"]["arrived"][i].get<int>()) arrived_at[a["arrivals"]["id"][i].get<std::string>()] = a["arrivals"]["arrival_s"][i].get<double>();
  ASSERT_FALSE(arrived_at.empty());
  std::size_t conflicts = 0, losing = 0;
  for (const json& fr : frames) {
    const double t = fr["t_s"].get<double>();
    ASSERT_EQ(fr["x"].size(), a["ids"].size());
    ASSERT_EQ(fr["phase"].get<std::string>().size(), a["ids"].size());
    std::vector<std::array<double, 3>> p;
    for (std::size_t i = 0; i < a["ids"].size(); ++i) {
      const auto row = rows.find({t, a["ids"][i].get<std::string>()});
      ASSERT_NE(row, rows.end()) << t;
      EXPECT_EQ(fr["x"][i].get<long long>(), std::llround(row->second[0]));
      EXPECT_EQ(fr["z"][i].get<long long>(), std::llround(row->second[2]));
      p.push_back(row->second);
      // An aircraft that has arrived is shown so (it flies on past its destination), never by its phase.
      const auto at = arrived_at.find(a["ids"][i].get<std::string>());
      EXPECT_EQ(fr["phase"].get<std::string>()[i] == 'x', at != arrived_at.end() && at->second <= t) << a["ids"][i] << " at " << t;
    }
    // Brute force over every pair, on the trace's positions.
    std::vector<int> want_conflict, want_losing;
    for (std::size_t i = 0; i < p.size(); ++i) {
      bool near = false, lost = false;
      for (std::size_t j = 0; j < p.size(); ++j) {
        if (i == j) continue;
        const double d = std::hypot(p[i][0] - p[j][0], p[i][1] - p[j][1], p[i][2] - p[j][2]);
        near = near || d <= 2.0 * r_safe;
        lost = lost || d < r_safe;
      }
      if (near) want_conflict.push_back(static_cast<int>(i));
      if (lost) want_losing.push_back(static_cast<int>(i));
    }
    EXPECT_EQ(fr["conflict"].get<std::vector<int>>(), want_conflict) << "t " << t;
    EXPECT_EQ(fr["losing"].get<std::vector<int>>(), want_losing) << "t " << t;
    conflicts += want_conflict.size();
    losing += want_losing.size();
  }
  EXPECT_GT(conflicts, 0u);
  // Every loss of pairs.csv, placed between its pair.
  EXPECT_EQ(a["losses"].size(), summary["los_pairs"].get<std::size_t>());
  for (const json& l : a["losses"]) EXPECT_TRUE(l.contains("x_m")) << l.dump();
}

TEST(SwarmPage, TheLossRateEndsAtTheSummarysAndArrivalsAreEveryRoutedAircraft) {
  const fs::path dir = flownSwarm(scratchDir() / "none", "none", 30.0);
  const json summary = summaryAt(dir);
  const json a = swarmPageData({dir})["animated"];
  const json& rate = a["rate"];
  EXPECT_EQ(rate["t_s"].back(), summary["simulated_s"]);
  EXPECT_EQ(rate["los_pairs"].back(), summary["los_pairs"]);
  EXPECT_EQ(rate["nmac_pairs"].back(), summary["nmac_pairs"]);
  EXPECT_NEAR(rate["flight_hours"].back().get<double>(), summary["flight_hours"].get<double>(), 1e-5);
  EXPECT_NEAR(rate["los_per_flight_hour"].back().get<double>(), summary["los_per_flight_hour"].get<double>(),
              1e-4 * summary["los_per_flight_hour"].get<double>());
  // Never decreasing: a loss counts from when it began.
  for (std::size_t i = 1; i < rate["los_pairs"].size(); ++i) EXPECT_LE(rate["los_pairs"][i - 1], rate["los_pairs"][i]);
  const json& arr = a["arrivals"];
  std::size_t arrived = 0;
  for (const json& v : arr["arrived"]) arrived += v.get<int>();
  EXPECT_EQ(arrived, summary["arrived"].get<std::size_t>());
  EXPECT_EQ(arr["id"].size() - arrived, summary["not_arrived"].get<std::size_t>());
  for (std::size_t i = 0; i < arr["id"].size(); ++i) {
    if (!arr["arrived"][i].get<int>()) continue;
    EXPECT_NEAR(arr["arrival_ratio"][i].get<double>(),
                arr["arrival_s"][i].get<double>() / arr["route_s"][i].get<double>(), 1e-4);
  }
}

// A trace of 25,000 aircraft over 3 samples (written here, not flown): every other aircraft drawn, every sample a
// frame, and the page's positions within its budget.
TEST(SwarmPage, ALargeTraceIsThinnedToItsBudget) {
  const fs::path dir = scratchDir() / "large";
  fs::create_directories(dir);
  const std::size_t n = 25000;
  std::string trace = "t_s,aircraft,id,equipped,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,phase,neighbours\n";
  std::string arrivals = "id,equipped,has_destination,arrived,arrival_s,route_s,arrival_ratio,flight_s,flown_m,extra_distance_m,extra_time_s\n";
  for (int k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < n; ++i)
      trace += std::to_string(k) + ".000," + std::to_string(i) + ",u" + std::to_string(i) + ",1," + std::to_string(i * 400) +
               ".000," + std::to_string(k * 50) + ".000,1000.000,50.0000,0.0000,0.0000,nominal,0\n";
  for (std::size_t i = 0; i < n; ++i) arrivals += "u" + std::to_string(i) + ",1,1,0,,100.000,,2.000,100.0,,\n";
  writeFile(dir / "trace.csv", trace);
  writeFile(dir / "arrivals.csv", arrivals);
  writeFile(dir / "pairs.csv", "a,b,kind,d_min_m,t_d_min_s,first_s,nmac\n");
  writeFile(dir / "summary.json", R"({"tool": "deconflict swarm", "scenario": "flows", "strategy": "none", "aircraft": 25000,
    "equipped": 25000, "r_safe_m": 150, "los_pairs": 0, "nmac_pairs": 0, "flight_hours": 13.89, "simulated_s": 2})");
  const json a = swarmPageData({dir})["animated"];
  EXPECT_EQ(a["traced"], n);
  EXPECT_EQ(a["every"], 2);  // 25,000 x 24 frames > 500,000
  ASSERT_EQ(a["ids"].size(), n / 2);
  EXPECT_EQ(a["ids"][1], "u2");
  ASSERT_EQ(a["frames"].size(), 3u);
  EXPECT_LE(a["frames"].size() * a["ids"].size(), kMaxFramePoints);
  EXPECT_EQ(a["frames"][2]["y"][0], 100);
  EXPECT_TRUE(a["frames"][0]["conflict"].empty());  // 400 m apart
}

TEST(SwarmPage, RunsOfFlowsAtSeveralDensitiesArePooledPerStrategyAndSayWhereLossesBegin) {
  const fs::path root = scratchDir();
  const fs::path base = flownSwarm(root / "base", "none", 30.0, 12);
  // Copies of one run, told they flew other densities and strategies with other counts (the page reads summary.json).
  const auto copy = [&](const std::string& name, const std::string& strategy, double density, int los, double hours) {
    const fs::path d = root / "study" / name;
    fs::create_directories(d);
    for (const char* f : {"trace.csv", "pairs.csv", "arrivals.csv", "scenario.yaml"}) fs::copy_file(base / f, d / f);
    json s = summaryAt(base);
    s["strategy"] = strategy;
    s["workload"]["density_per_km3"] = density;
    s["los_pairs"] = los;
    s["flight_hours"] = hours;
    writeFile(d / "summary.json", s.dump(2));
  };
  copy("a", "es", 1.0, 0, 2.0);
  copy("b", "es", 4.0, 3, 2.0);
  copy("c", "es", 4.0, 1, 2.0);  // pooled with b: 4 in 4 h
  copy("d", "es", 2.0, 0, 1.0);
  copy("e", "none", 1.0, 5, 1.0);
  copy("f", "none", 4.0, 10, 1.0);
  const std::vector<fs::path> dirs = swarmRunDirs({root / "study"});
  ASSERT_EQ(dirs.size(), 6u);
  EXPECT_EQ(dirs.front().filename(), "a");
  const json page = swarmPageData(dirs);
  ASSERT_EQ(page["density"].size(), 2u);
  const json& es = page["density"][0];
  EXPECT_EQ(es["strategy"], "es");
  EXPECT_EQ(es["density_per_km3"], json({1.0, 2.0, 4.0}));
  EXPECT_EQ(es["los_pairs"], json({0, 0, 4}));
  EXPECT_EQ(es["los_per_flight_hour"], json({0.0, 0.0, 1.0}));
  EXPECT_EQ(es["no_losses_at_density_per_km3"], 2.0);
  EXPECT_EQ(es["losses_from_density_per_km3"], 4.0);
  const json& none = page["density"][1];
  EXPECT_TRUE(none["no_losses_at_density_per_km3"].is_null());
  EXPECT_EQ(none["losses_from_density_per_km3"], 1.0);
  // One density alone is no study: no plot against density.
  EXPECT_TRUE(swarmPageData({root / "study" / "a"})["density"].empty());
  // Only the subdirectories that are swarm runs (root/study holds no summary.json); an empty directory, none.
  EXPECT_EQ(swarmRunDirs({root}), std::vector<fs::path>{root / "base"});
  fs::create_directories(root / "empty");
  EXPECT_TRUE(swarmRunDirs({root / "empty"}).empty());
}

TEST(SwarmPage, ABadFileIsNamedWithItsLineAndField) {
  const fs::path dir = flownSwarm(scratchDir() / "none", "none", 30.0, 6);
  writeFile(dir / "pairs.csv", "a,b,kind,d_min_m,t_d_min_s,first_s,nmac\nu0,u1,equipped-equipped,near,1,1,0\n");
  try {
    (void)swarmPageData({dir});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "pairs.csv").string() + ":2: d_min_m: not a number: 'near'");
  }
  writeFile(dir / "pairs.csv", "a,b,kind,d_min_m,t_d_min_s,first_s,nmac\n");
  fs::remove(dir / "arrivals.csv");
  try {
    (void)swarmPageData({dir});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "arrivals.csv").string() + ": missing (a swarm run before arrivals.csv was written: fly it again)");
  }
}

TEST(SwarmPage, ReportWritesTheSwarmPageAndRefusesASwarmAmongRuns) {
  const fs::path root = scratchDir();
  const fs::path dir = flownSwarm(root / "swarm", "none", 30.0, 6);
  const cli_test::Output o = cli_test::shell(cli_test::kCli + " report " + dir.string());
#if DECONFLICT_HAVE_PLOTLY
  ASSERT_EQ(o.status, 0) << o.text;
  const std::string html = readFile(dir / "report.html");
  EXPECT_NE(html.find("\"kind\":\"swarm\""), std::string::npos);
  EXPECT_NE(html.find("window.DeconflictPage"), std::string::npos);  // web/page.js, embedded
#endif
  const cli_test::Output run = cli_test::shell(cli_test::kCli + " run " + std::string(DECONFLICT_SOURCE_DIR) +
                                               "/scenarios/paper/case1.yaml --out " + (root / "case1").string());
  ASSERT_EQ(run.status, 0) << run.text;
  const cli_test::Output mixed =
      cli_test::shell(cli_test::kCli + " report " + (root / "case1").string() + " " + dir.string() + " -o " + (root / "x.html").string());
  EXPECT_NE(mixed.status, 0);
  EXPECT_NE(mixed.text.find(dir.string() + " holds a swarm run; report wants run directories"), std::string::npos) << mixed.text;
}

}  // namespace
}  // namespace deconflict::report

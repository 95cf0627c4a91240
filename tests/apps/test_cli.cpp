// The command-line contracts (docs/design.md sections 6 and 7), exercised through the real executable.
#include <gtest/gtest.h>

#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/sweep.hpp>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace deconflict::cli_test;

TEST(Cli, HelpListsEverySubcommand) {
  const Output o = shell(kCli + " --help");
  EXPECT_EQ(o.status, 0);
  for (const char* sub : {"run", "decide", "paper"}) EXPECT_NE(o.text.find(sub), std::string::npos) << sub;
  EXPECT_EQ(shell(kCli + " run --help").status, 0);
  EXPECT_NE(shell(kCli).status, 0);  // a subcommand is required
}

TEST(Cli, VersionNamesTheVersionAndTheCommit) {
  const Output o = shell(kCli + " --version");
  EXPECT_EQ(o.status, 0);
  EXPECT_EQ(o.text.rfind("deconflict ", 0), 0u) << o.text;
  EXPECT_NE(o.text.find(" (commit "), std::string::npos) << o.text;
}

TEST(Cli, SweepWithoutModelUsesTheDefaultModel) {
  // From a directory outside the repository: the model is found from the executable's directory upwards.
  const fs::path out = scratch("sweep-default-model");
  const Output o = shell("cd " + fs::temp_directory_path().string() + " && " + kCli +
                         " sweep --encounters 3 --strategy none --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  std::ifstream f(out / "summary.json");
  const auto summary = nlohmann::json::parse(f);
  const std::string model = summary["model_file"].get<std::string>();
  EXPECT_NE(model.find("scenarios/encounters/default.yaml"), std::string::npos) << model;
}

TEST(Cli, RunWritesTraceAndSummary) {
  const fs::path out = scratch("case1");
  const Output o = shell(kCli + " run " + kScenarios + "/case1.yaml --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  ASSERT_TRUE(fs::exists(out / "trace.csv"));
  std::ifstream csv(out / "trace.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,uav,id,x_m,y_m,z_m,", 0), 0u);
  std::ifstream js(out / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(js);
  for (const char* key : {"scenario", "strategy", "seed", "r_safe_m", "alert_threshold_m", "d_min_m", "t_d_min_s",
                          "loss_of_separation", "episodes", "commands_within_limits", "no_avoidance_d_min_m"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_FALSE(s["loss_of_separation"].get<bool>());
  EXPECT_FALSE(fs::exists(out / "report.html"));  // only with --report
  ASSERT_EQ(shell(kCli + " run " + kScenarios + "/case1.yaml --report --out " + out.string()).status, 0);
  EXPECT_GT(fs::file_size(out / "report.html"), 1000000u);  // Plotly is inlined
}

TEST(Cli, RunIsDeterministicToTheByte) {
  const fs::path a = scratch("det_a");
  const fs::path b = scratch("det_b");
  ASSERT_EQ(shell(kCli + " run " + kScenarios + "/case4.yaml --out " + a.string()).status, 0);
  ASSERT_EQ(shell(kCli + " run " + kScenarios + "/case4.yaml --out " + b.string()).status, 0);
  for (const char* f : {"trace.csv", "summary.json"}) {
    std::ifstream fa(a / f), fb(b / f);
    std::stringstream sa, sb;
    sa << fa.rdbuf();
    sb << fb.rdbuf();
    EXPECT_EQ(sa.str(), sb.str()) << f;
  }
}

TEST(Cli, BadScenarioStopsWithFileLineKeyAndWritesNothing) {
  const fs::path dir = scratch("bad");
  fs::create_directories(dir);
  std::ifstream in(kScenarios + "/case1.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("c_r: 0.01"), 9, "c_r: -3");
  std::ofstream(dir / "bad.yaml") << yaml;
  const fs::path out = dir / "out";
  const Output o = shell(kCli + " run " + (dir / "bad.yaml").string() + " --out " + out.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("bad.yaml:"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("avoidance.c_r"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, UnknownStrategyWritesNothing) {
  const fs::path out = scratch("unknown");
  const Output o = shell(kCli + " run " + kScenarios + "/case1.yaml --strategy zigzag --out " + out.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("zigzag"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, DecideAnswersEveryLineABlankOneWithAnError) {
  const fs::path dir = scratch("decide");
  fs::create_directories(dir);
  std::ofstream(dir / "in.jsonl")
      << R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[{"id":"b","position_m":[3000,50,0],"velocity_mps":[-50,0,0]}]})"
      << "\nnot json\n\n"
      << R"({"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[]})" << "\n";
  const Output o = shell(kCli + " decide < " + (dir / "in.jsonl").string());
  ASSERT_EQ(o.status, 0) << o.text;
  std::istringstream lines(o.text);
  std::vector<nlohmann::json> out;
  for (std::string l; std::getline(lines, l);) out.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(out.size(), 4u) << o.text;  // one answer per line: the n-th answer is the n-th request's
  EXPECT_EQ(out[0]["command"]["status"], "ok");
  EXPECT_EQ(out[1]["error"].get<std::string>().rfind("line 2: json: not valid JSON", 0), 0u);
  EXPECT_EQ(out[2]["error"], "line 3: json: blank line, expected an object (every line is answered)");
  EXPECT_FALSE(out[3]["conflict"].get<bool>());
}

TEST(Cli, DecideEsRobustKeepsTracksFromLineToLine) {
  const fs::path dir = scratch("decide-robust");
  fs::create_directories(dir);
  std::ofstream in(dir / "in.jsonl");
  for (int t = 0; t < 3; ++t) {
    in << R"({"t_s":)" << t << R"(,"ownship":{"position_m":[)" << 50 * t
       << R"(,0,0],"velocity_mps":[50,0,0]},"intruders":[{"id":"b","position_m":[)" << 3000 - 100 * t
       << R"(,50,0],"velocity_mps":[-50,0,0]}]})" << "\n";
  }
  in << R"({"t_s":1,"ownship":{"position_m":[0,0,0],"velocity_mps":[50,0,0]},"intruders":[]})" << "\n";
  in.close();
  const Output o = shell(kCli + " decide --strategy es-robust < " + (dir / "in.jsonl").string());
  ASSERT_EQ(o.status, 0) << o.text;
  std::istringstream lines(o.text);
  std::vector<nlohmann::json> out;
  for (std::string l; std::getline(lines, l);) out.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(out.size(), 4u) << o.text;
  EXPECT_EQ(out[2]["tracks"][0]["reports"], 3);
  EXPECT_EQ(out[2]["phase"], "avoiding");
  EXPECT_EQ(out[3]["error"].get<std::string>().rfind("line 4: t_s: must be after", 0), 0u) << out[3].dump();
  EXPECT_NE(shell(kCli + " decide --strategy fftc < /dev/null").status, 0);
}

TEST(Cli, PaperWritesJsonAndMarkdown) {
  const fs::path out = scratch("paper");
  const Output o = shell(kCli + " paper --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_TRUE(fs::exists(out / "paper.md"));
  std::ifstream js(out / "paper.json");
  const nlohmann::json p = nlohmann::json::parse(js);
  ASSERT_EQ(p["cases"].size(), 7u);
  ASSERT_EQ(p["table8"].size(), 10u);
  EXPECT_DOUBLE_EQ(p["cases"][0]["paper"]["d_min_minus_r_safe_m"].get<double>(), 46.2);
  EXPECT_TRUE(p["cases"][6]["paper"]["t_d_min_s"].is_null());
  EXPECT_NE(o.text.find("| 1 | 46.2 |"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_NE(o.text.find("paper report: " + (out / "report.html").string()), std::string::npos) << o.text;
}

}  // namespace

namespace {

TEST(Cli, CompareHasEveryStrategyTheGridAndCpu) {
  const fs::path out = scratch("compare");
  const Output o = shell(kCli + " compare --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  std::ifstream js(out / "compare.json");
  const nlohmann::json c = nlohmann::json::parse(js);
  ASSERT_EQ(c["case7"].size(), 7u);
  for (const auto& row : c["case7"]) {
    for (const char* key : {"strategy", "provenance", "d_min_minus_r_safe_m", "avoidance_duration_s", "returned_to_plan",
                            "return_time_s", "max_turn_rate_deg_s", "speed_min_mps", "speed_max_mps",
                            "max_path_deviation_m"})
      EXPECT_TRUE(row.contains(key)) << key;
  }
  EXPECT_EQ(c["grid"]["speeds_mps"], nlohmann::json({95, 97.5, 100, 102.5, 105}));
  ASSERT_EQ(c["grid"]["cells"].size(), 150u);  // 25 speed cells x 6 avoiding strategies
  int es_below = 0, robust_below = 0, robust_cells = 0;
  for (const auto& cell : c["grid"]["cells"]) {
    const bool below = cell["d_min_m"].get<double>() < cell["r_safe_m"].get<double>();
    if (cell["strategy"] == "es" && below) ++es_below;
    if (cell["strategy"] == "es-robust") {
      ++robust_cells;
      robust_below += below ? 1 : 0;
    }
  }
  EXPECT_EQ(es_below, 0);
  EXPECT_EQ(robust_cells, 25);
  EXPECT_EQ(robust_below, 0);
  ASSERT_EQ(c["cpu"].size(), 6u);
  for (const auto& row : c["cpu"]) EXPECT_GT(row["ns_per_decision"].get<double>(), 0.0) << row.dump();
  EXPECT_TRUE(fs::exists(out / "compare.md"));
}

}  // namespace

namespace {

// The scenario format documented in the README stays a valid scenario.
TEST(Cli, ReadmeScenarioExampleRuns) {
  std::ifstream in(std::string(DECONFLICT_SOURCE_DIR) + "/README.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  const auto begin = readme.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const auto end = readme.find("```", begin + 8);
  const fs::path dir = scratch("readme");
  fs::create_directories(dir);
  std::ofstream(dir / "example.yaml") << readme.substr(begin + 8, end - begin - 8);
  const Output o = shell(kCli + " run " + (dir / "example.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("loss of separation: no"), std::string::npos) << o.text;
}

// replay of an `--equipage own,all` sweep with a right-of-way rule flies each encounter again with every aircraft
// equipped, as the sweep flew it: its line is the sweep's byte for byte (the equipped pairs, `own` included).
TEST(Cli, ReplayOfAnEveryAircraftEquippedSweepReproducesItsLineByteForByte) {
  const fs::path dir = scratch("replay-all");
  const std::string model = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml";
  const Output sw = shell(kCli + " sweep --model " + model + " --encounters 8 --seed 6 --strategy es,orca " +
                          "--equipage own,all --right-of-way rules-of-the-air --out " + (dir / "sweep").string());
  ASSERT_EQ(sw.status, 0) << sw.text;
  int replayed = 0;
  for (const std::string strategy : {"es", "orca", "none"}) {
    for (const std::string index : {"0", "3", "7"}) {
      const Output r = shell(kCli + " replay " + (dir / "sweep").string() + " --encounter " + index + " --strategy " +
                             strategy + " --out " + (dir / ("replay-" + index + "-" + strategy)).string());
      EXPECT_EQ(r.status, 0) << r.text;
      EXPECT_NE(r.text.find("every aircraft equipped (equipage own,all)"), std::string::npos) << r.text;
      EXPECT_NE(r.text.find("-> line reproduced byte for byte"), std::string::npos) << r.text;
      ++replayed;
    }
  }
  EXPECT_EQ(replayed, 9);
}

// One engine: `run --integration sweep` on a replayed encounter gives its sweep line's numbers exactly, for every
// strategy.
TEST(Cli, RunWithTheSweepIntegrationReproducesASweepLine) {
  const fs::path dir = scratch("sweep-line");
  const std::string model = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml";
  const Output sw = shell(kCli + " sweep --model " + model + " --encounters 12 --seed 5 --strategy es,mvp,clairvoyant --out " +
                          (dir / "sweep").string());
  ASSERT_EQ(sw.status, 0) << sw.text;
  std::ifstream lines(dir / "sweep" / "encounters.jsonl");
  std::string line;
  int compared = 0;
  while (std::getline(lines, line)) {
    const nlohmann::json rec = nlohmann::json::parse(line);
    const std::string strategy = rec["strategy"];
    const std::string index = std::to_string(rec["index"].get<int>());
    if (rec["index"].get<int>() % 4 != 1) continue;  // a few encounters keep the test short
    const fs::path replay = dir / ("replay-" + index + "-" + strategy);
    ASSERT_EQ(shell(kCli + " replay " + (dir / "sweep").string() + " --encounter " + index + " --strategy " + strategy +
                    " --out " + replay.string()).status, 0);
    const fs::path run = dir / ("run-" + index + "-" + strategy);
    const Output r = shell(kCli + " run " + (replay / "encounter.yaml").string() + " --integration sweep --strategy " +
                           strategy + " --out " + run.string());
    ASSERT_EQ(r.status, 0) << r.text;
    std::ifstream js(run / "summary.json");
    const nlohmann::ordered_json flight = nlohmann::ordered_json::parse(js)["flight"];  // ids in scenario order
    for (const char* key : {"d_min_m", "t_d_min_s", "d_min_intruder", "loss_of_separation", "phase_at_d_min",
                            "first_alert_s", "modes", "infeasible_samples", "inside_samples", "path_deviation_m",
                            "time_off_plan_s", "extra_distance_m", "turn_effort_deg", "elevation_effort_deg_s"}) {
      EXPECT_EQ(nlohmann::json(flight[key]), rec[key]) << strategy << " encounter " << index << ": " << key;
    }
    std::size_t i = 0;
    for (const auto& [id, d] : flight["intruder_d_min_m"].items()) {
      EXPECT_EQ(d, rec["intruders"][i++]["d_min_m"]) << strategy << " encounter " << index << " intruder " << id;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 12);  // encounters 1, 5, 9 x three strategies and none, flown beside them
}


// The directory guard (docs/design.md section 7): another run's outputs are never overwritten without --force; the
// same run may write its own directory again.
TEST(Cli, RunRefusesAnotherRunsDirectoryUnlessForced) {
  const fs::path out = scratch("guard-run");
  ASSERT_EQ(shell(kCli + " run " + kScenarios + "/case1.yaml --out " + out.string()).status, 0);
  const std::string case1 = fileText(out / "summary.json");
  // The same run again: allowed.
  ASSERT_EQ(shell(kCli + " run " + kScenarios + "/case1.yaml --out " + out.string()).status, 0);
  EXPECT_EQ(fileText(out / "summary.json"), case1);
  // Another scenario, or the same with another strategy: refused, and nothing is touched.
  for (const std::string& other : {kScenarios + "/case2.yaml", kScenarios + "/case1.yaml --strategy none"}) {
    const Output o = shell(kCli + " run " + other + " --out " + out.string());
    EXPECT_NE(o.status, 0) << other;
    EXPECT_NE(o.text.find("holds a run of scenario case1 with es"), std::string::npos) << o.text;
    EXPECT_NE(o.text.find("--force"), std::string::npos) << o.text;
    EXPECT_EQ(fileText(out / "summary.json"), case1);
  }
  // Forced: overwritten.
  ASSERT_EQ(shell(kCli + " run " + kScenarios + "/case2.yaml --force --out " + out.string()).status, 0);
  EXPECT_NE(fileText(out / "summary.json").find("\"scenario\": \"case2\""), std::string::npos);
  // A sweep's directory is another run's too.
  const Output o = shell(kCli + " sweep --encounters 2 --strategy none --out " + out.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("holds a run of scenario case2 with es"), std::string::npos) << o.text;
}

TEST(Cli, SweepRefusesAnotherSweepsDirectoryUnlessForced) {
  const fs::path out = scratch("guard-sweep");
  const std::string sweep = kCli + " sweep --encounters 3 --strategy none --out " + out.string();
  ASSERT_EQ(shell(sweep + " --seed 1").status, 0);
  const std::string first = fileText(out / "summary.json");
  ASSERT_EQ(shell(sweep + " --seed 1").status, 0);  // the same sweep: allowed, the same bytes
  EXPECT_EQ(fileText(out / "summary.json"), first);
  const Output o = shell(sweep + " --seed 2");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("holds a sweep of 3 encounters, seed 1"), std::string::npos) << o.text;
  EXPECT_EQ(fileText(out / "summary.json"), first);
  EXPECT_NE(shell(kCli + " run " + kScenarios + "/case1.yaml --out " + out.string()).status, 0);
  ASSERT_EQ(shell(sweep + " --seed 2 --force").status, 0);
  EXPECT_NE(fileText(out / "summary.json"), first);
  // replay writes the encounter's run into the sweep's directory, and may do so again.
  const std::string replay = kCli + " replay " + out.string() + " --encounter 1 --strategy none";
  ASSERT_EQ(shell(replay).status, 0) << shell(replay).text;
  ASSERT_EQ(shell(replay).status, 0);
  const Output other = shell(kCli + " replay " + out.string() + " --encounter 2 --strategy none --out " +
                             (out / "replay-1-none").string());
  EXPECT_NE(other.status, 0);
  EXPECT_NE(other.text.find("holds a run of scenario enc-2-1 with none"), std::string::npos) << other.text;
}

TEST(Cli, SweepResumeTakesTheDirectorysSettingsAndRefusesOptionsThatDisagree) {
  const fs::path out = scratch("resume-options");
  // A sweep interrupted before its first block: its directory as io::SweepDirectory leaves it.
  deconflict::eval::SweepSpec spec;
  spec.model_file = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml";
  spec.model = deconflict::io::loadEncounterModel(spec.model_file);
  spec.seed = 5;
  spec.encounters = 3;
  spec.strategies = {"none"};
  (void)deconflict::io::SweepDirectory::create(spec, out);
  for (const std::string& bad : {std::string(" --seed 6"), std::string(" --encounters 4"),
                                 std::string(" --strategy es"), std::string(" --out ") + (out / "elsewhere").string()}) {
    const Output o = shell(kCli + " sweep --resume " + out.string() + bad);
    EXPECT_NE(o.status, 0) << bad;
    EXPECT_NE(o.text.find("disagrees with the sweep's"), std::string::npos) << o.text;
  }
  // Agreeing options, or none: it finishes with the directory's settings.
  Output o = shell(kCli + " sweep --resume " + out.string() + " --seed 5 --strategy none");
  ASSERT_EQ(o.status, 0) << o.text;
  const nlohmann::json summary = nlohmann::json::parse(fileText(out / "summary.json"));
  EXPECT_TRUE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["encounters_done"], 3);
  EXPECT_EQ(summary["model_file"], spec.model_file);
  o = shell(kCli + " sweep --resume " + out.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("complete sweep; there is nothing to resume"), std::string::npos) << o.text;
}

}  // namespace

namespace deconflict::cli_test {
namespace {

TEST(Cli, SwarmWritesItsScenarioAndRunFliesItAgainToTheSameFigures) {
  const fs::path dir = scratch("swarm_circle");
  const Output o = shell(kCli + " swarm circle --agents 4 --strategy es --out " + dir.string());
  ASSERT_EQ(o.status, 0) << o.text;
  for (const char* f : {"scenario.yaml", "summary.json", "pairs.csv", "arrivals.csv", "trace.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_NE(o.text.find("swarm circle: 4 aircraft"), std::string::npos) << o.text;
  const fs::path again = scratch("swarm_circle_run");
  const Output r = shell(kCli + " run " + (dir / "scenario.yaml").string() + " --integration sweep --out " + again.string());
  ASSERT_EQ(r.status, 0) << r.text;
  // Every figure but the timings, the tool and the workload's parameters (which only `swarm` knows).
  auto without_wall = [](const fs::path& p) {
    std::ifstream in(p);
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);
    for (const char* key : {"wall_s", "sim_s_per_wall_s", "tool", "agent_decision_us", "workload"}) j.erase(key);
    return j.dump(2);
  };
  EXPECT_EQ(without_wall(again / "summary.json"), without_wall(dir / "summary.json"));
  const auto swarm_summary = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_EQ(swarm_summary["workload"]["name"], "circle");
  EXPECT_EQ(swarm_summary["workload"]["agents"], 4);
  // arrivals.csv: one line per aircraft, its arrival against its route's straight-line time.
  std::ifstream arrivals(dir / "arrivals.csv");
  std::string header;
  std::getline(arrivals, header);
  EXPECT_EQ(header, "id,equipped,has_destination,arrived,arrival_s,route_s,arrival_ratio,flight_s,flown_m,extra_distance_m,extra_time_s");
  std::size_t lines = 0, arrived = 0;
  for (std::string l; std::getline(arrivals, l); ++lines)
    if (l.find(",1,1,1,") != std::string::npos) ++arrived;
  EXPECT_EQ(lines, 4u);
  EXPECT_EQ(arrived, swarm_summary["arrived"].get<std::size_t>());
  std::ifstream a(dir / "trace.csv"), b(again / "trace.csv");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}), std::string(std::istreambuf_iterator<char>(b), {}));
  // A bad workload is refused before anything is written.
  const fs::path bad_dir = scratch("swarm_bad");
  const Output bad = shell(kCli + " swarm spiral --out " + bad_dir.string());
  EXPECT_NE(bad.status, 0);
  EXPECT_FALSE(fs::exists(bad_dir));
}

}  // namespace
}  // namespace deconflict::cli_test

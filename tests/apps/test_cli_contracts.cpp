// One contract across the commands (issue 20, section 3): options refused naming the option as typed, strategy
// lists trimmed and each name once, one directory rule for every command that writes one, a directory of the wrong
// kind named for what it is, and an interrupted sweep that says what it did.
#include <gtest/gtest.h>

#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/sweep.hpp>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace deconflict::cli_test;

const std::string kModel = std::string(DECONFLICT_SOURCE_DIR) + "/scenarios/encounters/default.yaml";

// Each refused before anything is written; once "-1" became seed 18446744073709551615 silently, and 0 threads or a 0
// gust time reached the library's preconditions ("eval::runSweep: threads = 0 must be >= 1", "Wind::validate: ...").
TEST(CliContracts, BadNumbersAreRefusedNamingTheOptionAsTyped) {
  const fs::path out = scratch("bad-numbers");
  const std::string sweep = kCli + " sweep --model " + kModel + " --strategy none --out " + out.string();
  const std::string degrade = kCli + " degrade --model " + kModel + " --strategy none --levels perfect --out " + out.string();
  const std::string swarm = kCli + " swarm circle --agents 4 --strategy es --out " + out.string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {sweep + " --encounters 3 --seed -1", "--seed: must be a whole number >= 0, got -1"},
      {sweep + " --encounters 3 --seed 18446744073709551616", "--seed: must be a whole number >= 0 and <= 18446744073709551615"},
      {sweep + " --encounters -5", "--encounters: must be a whole number >= 1, got -5"},
      {sweep + " --encounters 0", "--encounters: must be a whole number >= 1, got 0"},
      {sweep + " --encounters 2.5", "--encounters: must be a whole number >= 1, got 2.5"},
      {sweep + " --encounters 3 --threads 0", "--threads: must be a whole number in [1, 1024], got 0"},
      {degrade + " --encounters 3 --threads 0", "--threads: must be a whole number in [1, 1024], got 0"},
      {degrade + " --encounters 3 --seed -1", "--seed: must be a whole number >= 0, got -1"},
      {degrade + " --encounters 3 --gust-tau-s 0", "--gust-tau-s: must be a finite number > 0, got 0"},
      {degrade + " --encounters 3 --gust-sigma-mps -1", "--gust-sigma-mps: must be a finite number >= 0, got -1"},
      {degrade + " --encounters 3 --t-phi-s -0.5", "--t-phi-s: must be a finite number >= 0, got -0.5"},
      {degrade + " --encounters 3 --wind-mps inf", "--wind-mps: must be a finite number, got inf"},
      // Past a physical bound: once "FixedWingLimits::validate: t_phi_s = 1e+09: ..." or accepted (a 1e6 m/s wind).
      {degrade + " --encounters 3 --t-phi-s 1e9", "--t-phi-s: duration 1e+09 s exceeds the bound 1e+06 s"},
      {degrade + " --encounters 3 --wind-mps -1e6", "--wind-mps: speed 1e+06 m/s exceeds the bound 1000 m/s"},
      {degrade + " --encounters 3 --gust-sigma-v-mps 5e3", "--gust-sigma-v-mps: speed 5000 m/s exceeds the bound 1000 m/s"},
      // Once "Scenario::validate: guidance: AvoidanceParams: r_safe_m = 1e+09: ...".
      {kCli + " run " + DECONFLICT_SOURCE_DIR + "/scenarios/daa/head_on.daa --r-safe-m 1e9 --out " + out.string(),
       "--r-safe-m: r_safe 1e+09 m exceeds the bound 1e+05 m"},
      {kCli + " run " + DECONFLICT_SOURCE_DIR + "/scenarios/daa/head_on.daa --c-r 11 --out " + out.string(),
       "--c-r: c_r 11 exceeds the bound 10"},
      {kCli + " replay " + kScenarios + " --encounter -1", "--encounter: must be a whole number >= 0, got -1"},
      {kCli + " run " + DECONFLICT_SOURCE_DIR + "/scenarios/daa/head_on.daa --duration-s 0 --out " + out.string(),
       "--duration-s: must be a finite number > 0, got 0"},
      // swarm's: once "-1" flew seed 18446744073709551615 and no neighbour cap, a NaN altitude was
      // "Scenario::validate: ownship.position_m = (2000, 0, nan) is not finite", and a density of 0 was refused with
      // the largest double written out in full.
      {swarm + " --seed -1", "--seed: must be a whole number >= 0, got -1"},
      {swarm + " --max-neighbours -1", "--max-neighbours: must be a whole number >= 0, got -1"},
      {swarm + " --trace-max-aircraft -2", "--trace-max-aircraft: must be a whole number >= 0, got -2"},
      {swarm + " --threads 0", "--threads: must be a whole number in [1, 1024], got 0"},
      {swarm + " --altitude-m nan", "--altitude-m: must be a finite number, got nan"},
      {swarm + " --altitude-m -2e7", "--altitude-m: distance from the origin 2e+07 m exceeds the bound 1e+07 m"},
      {swarm + " --radius-m 1e300", "--radius-m: distance from the origin 1e+300 m exceeds the bound 1e+07 m"},
      {swarm + " --speed-mps 1e9", "--speed-mps: speed 1e+09 m/s exceeds the bound 1000 m/s"},
      {swarm + " --r-safe-m inf", "--r-safe-m: must be a finite number > 0, got inf"},
      {swarm + " --density-per-km3 0", "--density-per-km3: must be a finite number > 0, got 0"},
      {swarm + " --duration-s 1e300", "--duration-s: duration 1e+300 s exceeds the bound 1e+06 s"},
  };
  for (const auto& [command, message] : cases) {
    const Output o = shell(command);
    EXPECT_NE(o.status, 0) << command;
    EXPECT_NE(o.text.find(message), std::string::npos) << command << "\n" << o.text;
    EXPECT_EQ(o.text.find("::"), std::string::npos) << o.text;  // no library function named
    EXPECT_FALSE(fs::exists(out)) << command;
  }
}

// Once "es,es" flew es twice and "es, none" was "unknown strategy ' none'".
TEST(CliContracts, StrategyListsAreTrimmedAndNameEachStrategyOnce) {
  const fs::path out = scratch("strategy-list");
  const std::string sweep = kCli + " sweep --model " + kModel + " --encounters 2 --out " + out.string();
  Output o = shell(sweep + " --strategy 'es,es'");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("--strategy: es is named twice"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(out));
  o = shell(sweep + " --strategy ' es , none'");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_EQ(jsonFile(out / "summary.json")["strategies"], nlohmann::json({"es", "none"}));
  const std::string degrade = kCli + " degrade --model " + kModel + " --encounters 2 --out " + (out / "d").string();
  o = shell(degrade + " --strategy 'none, none' --levels perfect");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("--strategy: none is named twice"), std::string::npos) << o.text;
  o = shell(degrade + " --strategy none --levels 'perfect, perfect'");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("--levels: perfect is named twice"), std::string::npos) << o.text;
  o = shell(degrade + " --strategy ' none' --levels ' perfect, radar'");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_EQ(jsonFile(out / "d" / "degrade.json")["strategies"], nlohmann::json({"none"}));
}

// Once degrade wrote into a sweep's directory and had no --force: the rule of run, sweep and paper.
TEST(CliContracts, DegradeRefusesAnotherCommandsDirectoryUnlessForced) {
  const fs::path out = scratch("guard-degrade");
  ASSERT_EQ(shell(kCli + " sweep --model " + kModel + " --encounters 2 --strategy none --out " + out.string()).status, 0);
  const std::string summary = fileText(out / "summary.json");
  const std::string degrade =
      kCli + " degrade --model " + kModel + " --encounters 2 --strategy none --levels perfect --out " + out.string();
  Output o = shell(degrade);
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find(out.string() + " holds a sweep of 2 encounters, seed 1"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("pass --force"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(out / "degrade.json"));
  EXPECT_EQ(fileText(out / "summary.json"), summary);
  o = shell(degrade + " --force");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_TRUE(fs::exists(out / "degrade.json"));
  // degrade's own directory takes degrade again; a run is refused it.
  const fs::path own = scratch("guard-degrade-own");
  const std::string again = kCli + " degrade --model " + kModel + " --encounters 2 --strategy none --levels perfect --out " +
                            own.string();
  ASSERT_EQ(shell(again).status, 0);
  ASSERT_EQ(shell(again).status, 0);
  o = shell(kCli + " run " + kScenarios + "/case1.yaml --out " + own.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("holds the outputs of deconflict degrade"), std::string::npos) << o.text;
}

// Once "trace.csv: cannot open" for export-daa of a sweep and "cannot open encounter_model.yaml" for replay of a run.
TEST(CliContracts, ADirectoryOfTheWrongKindIsNamedForWhatItIs) {
  const fs::path sweep = scratch("wrong-kind-sweep");
  const fs::path run = scratch("wrong-kind-run");
  ASSERT_EQ(shell(kCli + " sweep --model " + kModel + " --encounters 2 --strategy none --out " + sweep.string()).status, 0);
  ASSERT_EQ(shell(kCli + " run " + kScenarios + "/case1.yaml --out " + run.string()).status, 0);
  Output o = shell(kCli + " export-daa " + sweep.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find(sweep.string() + " holds a sweep of 2 encounters, seed 1, model " + kModel +
                        ", strategies none; export-daa wants a run's directory"),
            std::string::npos)
      << o.text;
  EXPECT_NE(o.text.find("deconflict replay SWEEP_DIR --encounter I"), std::string::npos) << o.text;
  o = shell(kCli + " replay " + run.string() + " --encounter 0");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find(run.string() + " holds a run of scenario case1 with es; replay wants a sweep's directory"),
            std::string::npos)
      << o.text;
  EXPECT_FALSE(fs::exists(run / "replay-0-es"));
  o = shell(kCli + " sweep --resume " + run.string());
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find(run.string() + " holds a run of scenario case1 with es; sweep --resume wants an interrupted "
                                       "sweep's directory"),
            std::string::npos)
      << o.text;
  // A bad strategy name is the option's, not that of the encounter file replay would have written first.
  o = shell(kCli + " replay " + sweep.string() + " --encounter 1 --strategy zigzag");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find("deconflict: --strategy: unknown strategy 'zigzag' (known: "), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(sweep / "replay-1-zigzag"));
}

// Once the plain command over an interrupted sweep started it afresh without a word.
TEST(CliContracts, TheSameSweepOverItsInterruptedDirectoryPointsToResume) {
  const fs::path out = scratch("interrupted-rerun");
  deconflict::eval::SweepSpec spec;
  spec.model_file = kModel;
  spec.model = deconflict::io::loadEncounterModel(spec.model_file);
  spec.seed = 5;
  spec.encounters = 3;
  spec.strategies = {"none"};
  (void)deconflict::io::SweepDirectory::create(spec, out);  // interrupted before its first block
  const std::string sweep =
      kCli + " sweep --model " + kModel + " --encounters 3 --seed 5 --strategy none --out " + out.string();
  Output o = shell(sweep);
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.text.find(out.string() + " holds this sweep, interrupted after 0 of 3 encounters; `deconflict sweep "
                                       "--resume " + out.string() + "` finishes it, or pass --force to start it afresh"),
            std::string::npos)
      << o.text;
  o = shell(sweep + " --force");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_TRUE(jsonFile(out / "summary.json")["complete"].get<bool>());
}

// Once "wall time 3.6s (3.59 s)", and progress said "(rank 0)" without MPI and showed only on a terminal.
TEST(CliContracts, SweepPrintsItsWallTimeOnceAndItsProgressIntoALog) {
  const fs::path out = scratch("sweep-lines");
  const fs::path log = scratch("sweep-lines.stderr");
  const Output o = shell("{ " + kCli + " sweep --model " + kModel + " --encounters 3 --strategy none --out " +
                         out.string() + " 2>" + log.string() + "; }");
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_TRUE(std::regex_search(o.text, std::regex("\n  wall time [0-9]+\\.[0-9] s with 1 thread\\(s\\) x 1 rank\\(s\\);")))
      << o.text;
  const std::string progress = fileText(log);
  EXPECT_TRUE(std::regex_search(progress, std::regex("^  3/3 encounters, [0-9]+/s\n$"))) << progress;
  EXPECT_EQ(progress.find("rank"), std::string::npos) << progress;
  EXPECT_EQ(progress.find('\r'), std::string::npos) << progress;  // a log gets whole lines
}

// Once stdout said "sweep: 20000 encounters" with the rates of the 4,610 done.
TEST(CliContracts, AnInterruptedSweepSaysHowFarItGot) {
  const fs::path out = scratch("interrupted-lines");
  const fs::path log = scratch("interrupted-lines.log");
  // Interrupted once its first block is on disk.
  const int status = interruptedWhen(kCli + " sweep --model " + kModel + " --encounters 20000 --strategy es,none --out " +
                                         out.string(),
                                     log, "[ -s " + (out / "encounters.jsonl").string() + " ]");
  const std::string text = fileText(log);
  ASSERT_EQ(status, 130) << text;
  const nlohmann::json summary = jsonFile(out / "summary.json");
  ASSERT_FALSE(summary["complete"].get<bool>());
  const std::string done = summary["encounters_done"].dump();
  EXPECT_NE(text.find("sweep: INTERRUPTED after " + done + " of 20000 encounters (the rates below are of the " + done +
                      " done)"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("sweep: 20000 encounters"), std::string::npos) << text;
  EXPECT_NE(text.find("sweep interrupted by SIGINT after " + done + " of 20000 encounters; `deconflict sweep --resume"),
            std::string::npos)
      << text;
}


// Once the handler was installed over an ignored SIGINT: a script's background sweep stopped on the Ctrl-C meant for
// the script. Started ignoring SIGINT, it keeps ignoring it and finishes, complete.
TEST(CliContracts, ASweepStartedIgnoringSigintRunsToTheEnd) {
  const fs::path out = scratch("ignored-sigint");
  const fs::path log = scratch("ignored-sigint.log");
  const int status = interruptedWhen(kCli + " sweep --model " + kModel + " --encounters 3000 --strategy es,none --out " +
                                         out.string(),
                                     log, "[ -s " + (out / "encounters.jsonl").string() + " ]", /*job_control=*/false);
  const std::string text = fileText(log);
  ASSERT_EQ(status, 0) << text;
  const nlohmann::json summary = jsonFile(out / "summary.json");
  EXPECT_TRUE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["encounters_done"], 3000);
  EXPECT_NE(text.find("sweep: 3000 encounters"), std::string::npos) << text;
}

// Once "intruders: at least one intruder is needed": a plan flown alone is a fair thing to ask, with every strategy.
// Nothing to avoid: no episode, d_min and its time and intruder null (JSON has no infinity), the ownship alone in
// the trace, flown exactly as `none` flies it.
TEST(CliContracts, AScenarioWithoutIntrudersFliesThePlanAlone) {
  const fs::path dir = scratch("alone");
  fs::create_directories(dir);
  const std::string scenario = "name: alone\nduration_s: 30\navoidance: {r_safe_m: 556, c_r: 0.01}\n"
                               "ownship:\n  position_m: [0, 0, 100]\n  velocity_mps: [50, 0, 0]\n"
                               "  heading_rate_rad_s: 0.02\n";
  std::ofstream(dir / "left-out.yaml") << scenario;
  std::ofstream(dir / "empty.yaml") << scenario << "intruders: []\n";
  ASSERT_EQ(shell(kCli + " run " + (dir / "left-out.yaml").string() + " --strategy none --out " + (dir / "none").string())
                .status,
            0);
  const std::string plan = fileText(dir / "none" / "trace.csv");
  int flown = 0;
  for (const char* strategy : {"es", "es-robust", "fftc", "dapf", "orca", "mvp", "none", "clairvoyant"}) {
    for (const char* file : {"left-out.yaml", "empty.yaml"}) {
      const fs::path out = dir / (std::string(strategy) + "-" + file);
      const Output o = shell(kCli + " run " + (dir / file).string() + " --strategy " + strategy + " --report --out " +
                             out.string());
      ASSERT_EQ(o.status, 0) << strategy << " " << file << "\n" << o.text;
      EXPECT_NE(o.text.find("no intruder: the plan flown alone"), std::string::npos) << o.text;
      const nlohmann::json s = jsonFile(out / "summary.json");
      for (const char* key : {"d_min_m", "d_min_minus_r_safe_m", "t_d_min_s", "d_min_intruder", "no_avoidance_d_min_m",
                              "no_avoidance_t_d_min_s"})
        EXPECT_TRUE(s[key].is_null()) << strategy << " " << key << " = " << s[key];
      EXPECT_FALSE(s["loss_of_separation"].get<bool>());
      EXPECT_TRUE(s["episodes"].empty()) << strategy;
      EXPECT_EQ(s["intruders"], nlohmann::json::array());
      EXPECT_TRUE(s["flight"]["t_d_min_s"].is_null()) << strategy;
      // Nothing to avoid: every strategy flies the plan, sample for sample (the trace names the strategy nowhere;
      // the clairvoyant bound once turned off it to pursue it, 127 m away).
      EXPECT_TRUE(fileText(out / "trace.csv") == plan) << strategy << " does not fly the plan as none does";
      EXPECT_EQ(s["max_plan_offset_m"], 0.0) << strategy;
      EXPECT_TRUE(fs::exists(out / "report.html"));
      ++flown;
    }
  }
  EXPECT_EQ(flown, 16);
}


std::string readme() { return fileText(fs::path(DECONFLICT_SOURCE_DIR) / "README.md"); }

// Once the table lacked degrade and export-daa.
TEST(CliContracts, ReadmeCommandTableListsEverySubcommand) {
  const Output help = shell(kCli + " --help");
  ASSERT_EQ(help.status, 0);
  const auto list = help.text.find("Subcommands:\n");
  ASSERT_NE(list, std::string::npos) << help.text;
  std::istringstream lines(help.text.substr(list + 13));
  const std::string text = readme();
  int listed = 0;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string name;
    if (!(words >> name)) continue;
    EXPECT_NE(text.find("\n| `" + name + "` |"), std::string::npos) << name << " is not in README's command table";
    ++listed;
  }
  EXPECT_GE(listed, 9);
}

// Once the README showed digits that `decide` does not print (561.56 for 561.5600000000001, ...).
TEST(CliContracts, ReadmeDecideExampleIsWhatDecidePrints) {
  const std::string text = readme();
  const auto echo = text.find("echo '{\"ownship\"");
  ASSERT_NE(echo, std::string::npos);
  const auto close = text.find("' | build/bin/deconflict decide\n", echo);
  ASSERT_NE(close, std::string::npos);
  const auto shown = text.find("```json\n", close);
  ASSERT_NE(shown, std::string::npos);
  const std::string answer = text.substr(shown + 8, text.find('\n', shown + 8) - shown - 8);
  const fs::path dir = scratch("readme-decide");
  fs::create_directories(dir);
  std::ofstream(dir / "in.jsonl") << text.substr(echo + 6, close - echo - 6) << "\n";
  const Output o = shell(kCli + " decide < " + (dir / "in.jsonl").string());
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_EQ(o.text, answer + "\n");
}

// Once "recovery start - s" for an episode still open at the end of the flight.
TEST(CliContracts, RunPrintsATimeThatNeverCameAsAWord) {
  const fs::path out = scratch("null-times");
  const Output o = shell(kCli + " run " + kScenarios + "/case1.yaml --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("  episode 1: start 7.00 s, recovery start 27.00 s, end 76.00 s, avoidance 20.00 s, "
                        "recovery 49.00 s, d_min 600.67 m\n"),
            std::string::npos)
      << o.text;
  EXPECT_NE(o.text.find("  episode 2: start 92.00 s, recovery start none, end none (still open at the end), "
                        "avoidance none, recovery none, d_min "),
            std::string::npos)
      << o.text;
  EXPECT_EQ(o.text.find("- s"), std::string::npos) << o.text;
  EXPECT_EQ(o.text.find("- m"), std::string::npos) << o.text;
}


// Once degrade exited 130 and wrote nothing. Now the levels done are written, marked incomplete, the plain command
// is refused over them, and --resume flies the others to the bytes of an uninterrupted run.
TEST(CliContracts, AnInterruptedDegradeLeavesItsLevelsAndResumes) {
  const fs::path whole = scratch("degrade-whole");
  const fs::path cut = scratch("degrade-cut");
  const fs::path log = scratch("degrade-cut.log");
  const std::string degrade = kCli + " degrade --model " + kModel +
                              " --encounters 1500 --seed 3 --strategy es,none --levels perfect,adsb-good,radar";
  ASSERT_EQ(shell(degrade + " --out " + whole.string()).status, 0);
  // Interrupted once the first level is done (its progress line is in the log).
  const int status =
      interruptedWhen(degrade + " --out " + cut.string(), log, "grep -q \"level perfect: 1500/1500\" " + log.string());
  const std::string text = fileText(log);
  ASSERT_EQ(status, 130) << text;
  const nlohmann::json partial = jsonFile(cut / "degrade.json");
  ASSERT_FALSE(partial["complete"].get<bool>());
  const int levels = partial["levels_done"].get<int>();
  ASSERT_GE(levels, 1);
  ASSERT_LT(levels, 3);  // the interruption fell inside the run
  EXPECT_EQ(partial["results"].size(), 2u * static_cast<unsigned>(levels));
  EXPECT_NE(text.find("degrade interrupted by SIGINT after " + std::to_string(levels) +
                      " of 3 levels; the same command with --resume flies the others"),
            std::string::npos)
      << text;
  EXPECT_NE(fileText(cut / "degrade.md").find("not flown"), std::string::npos);
  EXPECT_FALSE(fs::exists(cut / "degrade.html"));
  Output again = shell(degrade + " --out " + cut.string());
  EXPECT_NE(again.status, 0);
  EXPECT_NE(again.text.find(cut.string() + " holds a degrade interrupted after " + std::to_string(levels) +
                            " of 3 levels; the same command with --resume finishes it"),
            std::string::npos)
      << again.text;
  again = shell(kCli + " degrade --model " + kModel + " --encounters 1500 --seed 4 --strategy es,none "
                "--levels perfect,adsb-good,radar --resume --out " + cut.string());
  EXPECT_NE(again.status, 0);
  EXPECT_NE(again.text.find("was flown with other options"), std::string::npos) << again.text;
  ASSERT_EQ(shell(degrade + " --resume --out " + cut.string()).status, 0);
  for (const char* f : {"degrade.json", "degrade.md", "degrade.html"})
    EXPECT_TRUE(fileText(cut / f) == fileText(whole / f)) << f << " differs from the uninterrupted run's";
  again = shell(degrade + " --resume --out " + cut.string());
  EXPECT_NE(again.status, 0);
  EXPECT_NE(again.text.find("is a complete degrade; there is nothing to resume"), std::string::npos) << again.text;
}


// Once paper exited 130 with nothing but the run directories of the cases it had flown.
TEST(CliContracts, AnInterruptedPaperWritesTheCasesDoneAndSaysSo) {
  const fs::path out = scratch("paper-cut");
  const fs::path log = scratch("paper-cut.log");
  const int status = interruptedWhen(kCli + " paper --out " + out.string(), log,
                                     "[ -s " + (out / "case1" / "summary.json").string() + " ]");
  const std::string text = fileText(log);
  ASSERT_EQ(status, 130) << text;
  const nlohmann::json partial = jsonFile(out / "paper.json");
  ASSERT_FALSE(partial["complete"].get<bool>());
  const std::size_t cases = partial["cases"].size();
  ASSERT_GE(cases, 1u);
  ASSERT_LT(cases, 7u);
  for (std::size_t k = 1; k <= cases; ++k) EXPECT_TRUE(fs::exists(out / ("case" + std::to_string(k)) / "summary.json"));
  EXPECT_NE(fileText(out / "paper.md").find("**Incomplete**: interrupted after " + std::to_string(cases) + " of 7 cases"),
            std::string::npos);
  EXPECT_NE(text.find("paper interrupted by SIGINT after " + std::to_string(cases) + " of 7 cases; " + out.string() +
                      " holds those done"),
            std::string::npos)
      << text;
  EXPECT_FALSE(fs::exists(out / "report.html"));
  // Run again, it flies them all.
  ASSERT_EQ(shell(kCli + " paper --out " + out.string()).status, 0);
  EXPECT_FALSE(jsonFile(out / "paper.json").contains("complete"));
  EXPECT_EQ(jsonFile(out / "paper.json")["cases"].size(), 7u);
}

}  // namespace

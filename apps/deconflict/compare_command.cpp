// deconflict compare [--out DIR]: the paper's comparison (case 7, Tables 9-11, Table 12) run for real, on the same
// fixed-wing model, for ES, the two baselines of the paper (FFTC, DAPF, reconstructed) and two published peers
// (ORCA as in RVO2-3D, MVP as in BlueSky). Writes DIR/compare.json and DIR/compare.md (docs/comparison.md says how
// every figure is obtained).
#include "commands.hpp"

#include <deconflict/io.hpp>
#include <deconflict/strategies/baselines.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace deconflict::app {
namespace {

using ojson = nlohmann::ordered_json;
namespace fs = std::filesystem;

constexpr std::array<const char*, 6> kCase7Strategies = {"es", "fftc", "dapf", "orca", "mvp", "none"};
constexpr std::array<const char*, 5> kAvoiding = {"es", "fftc", "dapf", "orca", "mvp"};
constexpr std::array<double, 5> kGridSpeeds = {95.0, 97.5, 100.0, 102.5, 105.0};
// Within this distance of the planned path (m) the UAV counts as back on its plan: a tenth of a second of flight at
// 100 m/s, well below the hundreds of metres an avoidance moves it, well above the path-tracking ripple.
constexpr double kReturnTolerance = 10.0;

struct CompareOptions {
  std::string out = "out/compare";
  std::string scenario;
  std::string bench;
  bool skip_cpu = false;
};

std::string fmt(const ojson& j, int decimals) {
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  return io::tableCell(j, decimals);
}

// Distance from a point to the planned path (not to the planned position at the same time: a UAV that lags along
// its track is still on its path). Coarse search over plan time at 1 s, then golden-section refinement.
double pathDistance(const core::PlannedPath& plan, const Vec3& p, double t_end_s) {
  double best_s = 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (double s = 0.0; s <= t_end_s; s += 1.0) {
    const double d = (plan.at(s).position_m - p).squaredNorm();
    if (d < best) {
      best = d;
      best_s = s;
    }
  }
  double lo = std::max(0.0, best_s - 1.0), hi = best_s + 1.0;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 40; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if ((plan.at(a).position_m - p).squaredNorm() < (plan.at(b).position_m - p).squaredNorm()) hi = b;
    else lo = a;
  }
  return std::sqrt(std::min(best, (plan.at(0.5 * (lo + hi)).position_m - p).squaredNorm()));
}

// Keeps the ownship's positions every 0.1 s for the path metrics.
class OwnshipTrack final : public sim::TraceSink {
 public:
  void write(const sim::TraceRow& row) override {
    if (row.uav != 0) return;
    if (row.phase == core::Phase::kAvoiding) {
      avoidance_turn_rate_requested_max_rad_s =
          std::max(avoidance_turn_rate_requested_max_rad_s, std::abs(row.command.turn_rate_requested_rad_s));
    }
    if (count_++ % 10 != 0) return;
    t.push_back(row.t_s);
    p.push_back(row.position_m);
  }
  std::vector<double> t;
  std::vector<Vec3> p;
  double avoidance_turn_rate_requested_max_rad_s = 0.0;  ///< what the avoidance logic asked for

 private:
  long count_ = 0;
};

struct Flown {
  sim::RunResult run;
  strategies::ParameterList params;
  std::string provenance;
};

Flown fly(const sim::Scenario& s, const std::string& name, sim::TraceSink* sink) {
  auto strategy = strategies::makeStrategy(name, io::strategyContext(s));
  Flown f;
  f.run = sim::simulate(s, *strategy, sink);
  f.params = strategies::strategyParameters(*strategy);
  f.provenance = std::string(core::toString(strategy->provenance()));
  return f;
}

ojson paramsJson(const strategies::ParameterList& list) {
  ojson j = ojson::object();
  for (const auto& [k, v] : list) j[k] = io::roundedJson(v);
  return j;
}

ojson case7Row(const sim::Scenario& s, const std::string& name, Flown& f, const OwnshipTrack& track) {
  const sim::RunMetrics& m = f.run.metrics;
  const double r_safe = s.guidance.avoidance.r_safe_m;
  const core::PlannedPath plan = s.ownship.plan();
  const double horizon = s.duration_s + 120.0;

  // The first encounter: the first episode's avoidance phase (to the run's end if it never ended). Case 7's
  // ownship circles back towards the intruder late in the run; later episodes are counted in "episodes".
  const double avoidance = m.episodes.empty() ? 0.0
                                              : (m.episodes.front().recovery_start_s >= 0.0 ? m.episodes.front().recovery_start_s
                                                                                            : s.duration_s) -
                                                    m.episodes.front().start_s;
  const double window_end = m.episodes.size() > 1 ? m.episodes[1].start_s : s.duration_s;

  // Path metrics from the positions every 0.1 s; the deviation over the first encounter. Back on the plan: the first time after the end of the first
  // avoidance phase that the UAV is within kReturnTolerance of its planned path (a later encounter may take it
  // away again; the paper's question is whether the strategy brings it back at all).
  double max_dev = 0.0;
  double return_time = -1.0;
  const double end_avoid = m.episodes.empty()
                               ? 0.0
                               : (m.episodes.front().recovery_start_s >= 0.0 ? m.episodes.front().recovery_start_s
                                                                              : s.duration_s);
  bool left_plan = false;
  for (std::size_t i = 0; i < track.t.size(); ++i) {
    const double d = pathDistance(plan, track.p[i], horizon);
    if (track.t[i] <= window_end) max_dev = std::max(max_dev, d);
    if (d > kReturnTolerance) left_plan = true;
    if (return_time < 0.0 && track.t[i] >= end_avoid && d <= kReturnTolerance && (left_plan || m.episodes.empty()))
      return_time = track.t[i] - end_avoid;
  }
  if (m.episodes.empty()) return_time = 0.0;
  const bool returned = return_time >= 0.0;
  ojson row;
  row["strategy"] = name;
  row["provenance"] = f.provenance;
  row["d_min_minus_r_safe_m"] = io::roundedJson(m.d_min_m - r_safe);
  row["avoidance_duration_s"] = m.episodes.empty() ? ojson(nullptr) : io::roundedJson(avoidance);
  row["returned_to_plan"] = returned;
  row["return_time_s"] = returned ? io::roundedJson(return_time) : ojson(nullptr);
  row["max_turn_rate_deg_s"] = io::roundedJson(radToDeg(track.avoidance_turn_rate_requested_max_rad_s));
  row["speed_min_mps"] = io::roundedJson(m.speed_min_mps);
  row["speed_max_mps"] = io::roundedJson(m.speed_max_mps);
  row["max_path_deviation_m"] = io::roundedJson(max_dev);
  // Beside the fields: what was flown (the model caps it at the limit) and the run's own checks.
  row["max_turn_rate_flown_deg_s"] = io::roundedJson(radToDeg(m.turn_rate_flown_max_rad_s));
  row["max_turn_rate_requested_run_deg_s"] = io::roundedJson(radToDeg(m.turn_rate_requested_max_rad_s));
  row["d_min_m"] = io::roundedJson(m.d_min_m);
  row["t_d_min_s"] = io::roundedJson(m.t_d_min_s);
  row["episodes"] = m.episodes.size();
  row["commands_within_limits"] = m.commands_within_limits;
  return row;
}

// Case 7 with the initial speeds of UAV(a) and UAV(b) set, directions kept. Everything else is case 7's: positions,
// UAV(a)'s planned heading rate (so its planned turn radius grows with its speed), UAV(b)'s unknown acceleration.
sim::Scenario gridScenario(const sim::Scenario& case7, double speed_a, double speed_b) {
  sim::Scenario s = case7;
  s.ownship.velocity_mps = case7.ownship.velocity_mps.normalized() * speed_a;
  s.intruders.front().motion.velocity_mps = case7.intruders.front().motion.velocity_mps.normalized() * speed_b;
  s.name = case7.name + "_grid";
  return s;
}

fs::path findBench(const std::string& option) {
  if (!option.empty()) return option;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path sibling = exe.parent_path() / "deconflict_bench";
    if (fs::exists(sibling, ec)) return sibling;
  }
  return {};
}

// Table 12: the registered Google Benchmarks BM_Decide_<strategy> (bench/bench_strategies.cpp), run by the bench
// executable in a child process with JSON output, so the CLI does not link the benchmark library.
ojson runCpu(const fs::path& bench, std::string& context_note) {
  if (bench.empty())
    throw std::runtime_error("deconflict_bench not found next to the executable; build it (cmake --build build) or pass "
                             "--bench PATH, or --no-cpu to skip Table 12");
  const std::string cmd = "'" + bench.string() + "' --benchmark_filter='^BM_Decide_' --benchmark_format=json 2>/dev/null";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run " + bench.string());
  std::string text;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) text.append(buf.data(), n);
  const int status = pclose(pipe);
  if (status != 0) throw std::runtime_error(bench.string() + " failed (status " + std::to_string(status) + ")");
  const ojson j = ojson::parse(text);
  if (j.contains("context")) {
    const auto& c = j["context"];
    std::ostringstream s;
    s << c.value("num_cpus", 0) << " CPUs at " << c.value("mhz_per_cpu", 0) << " MHz, "
      << c.value("library_build_type", std::string("?")) << " benchmark library, " << c.value("date", std::string(""));
    context_note = s.str();
  }
  ojson rows = ojson::array();
  for (const char* name : kAvoiding) {
    const std::string bm = std::string("BM_Decide_") + name;
    ojson row;
    row["strategy"] = name;
    row["benchmark"] = bm;
    row["ns_per_decision"] = nullptr;
    for (const auto& b : j["benchmarks"]) {
      if (b.value("name", std::string()) != bm) continue;
      const std::string unit = b.value("time_unit", std::string("ns"));
      const double scale = unit == "ns" ? 1.0 : unit == "us" ? 1e3 : unit == "ms" ? 1e6 : 1e9;
      row["ns_per_decision"] = io::roundedJson(b["cpu_time"].get<double>() * scale);
      row["iterations"] = b.value("iterations", 0);
    }
    // The paper's Table 12 (MATLAB R2014a, Xeon E3-1225 v6 3.3 GHz): mean of ten runs, in 1e-5 s.
    if (std::string(name) == "es") row["paper_matlab_us"] = 30.36;
    else if (std::string(name) == "dapf") row["paper_matlab_us"] = 89.847;
    else if (std::string(name) == "fftc") row["paper_matlab_us"] = 3890.0;
    else row["paper_matlab_us"] = nullptr;
    rows.push_back(row);
  }
  return rows;
}

std::string markdown(const ojson& j) {
  std::ostringstream md;
  md << "# deconflict compare\n\n";
  md << "Command: `" << j["command"].get<std::string>() << "`. Scenario: `" << j["scenario"].get<std::string>()
     << "`, r_safe " << fmt(j["r_safe_m"], 0) << " m. FFTC and DAPF are **reconstructed** (our derivation; the "
     << "sources' bodies could not be read); ORCA, MVP and ES are **published** algorithms, in our code. "
     << "Provenance is in every row.\n\n";
  md << "## Case 7\n\n";
  md << "| strategy | provenance | d_min - r_safe (m) | avoidance (s) | returned to plan | return time (s) | "
        "max turn rate requested in avoidance / flown (deg/s, limit "
     << fmt(j["turn_rate_limit_deg_s"], 0)
     << ") | speed min-max (m/s) | max path deviation (m) |\n|---|---|---:|---:|---|---:|---:|---:|---:|\n";
  for (const auto& r : j["case7"]) {
    md << "| " << r["strategy"].get<std::string>() << " | " << r["provenance"].get<std::string>() << " | "
       << fmt(r["d_min_minus_r_safe_m"], 1) << " | " << fmt(r["avoidance_duration_s"], 0) << " | "
       << fmt(r["returned_to_plan"], 0) << " | " << fmt(r["return_time_s"], 1) << " | "
       << fmt(r["max_turn_rate_deg_s"], 1) << " / " << fmt(r["max_turn_rate_flown_deg_s"], 1) << " | "
       << fmt(r["speed_min_mps"], 1) << "-" << fmt(r["speed_max_mps"], 1) << " | " << fmt(r["max_path_deviation_m"], 0)
       << " |\n";
  }
  md << "\nPaper (Fig. 11): d_min - r_safe FFTC 0.5 m, DAPF 46.9 m, ES 46.2 m; avoidance 24 s, 36 s, 19 s; only ES "
        "returns to its plan.\n";
  md << "\n## Grid (Tables 9-11): d_min (m), UAV(b) speed down, UAV(a) speed across\n";
  const auto& grid = j["grid"];
  for (const auto& c : grid["below_r_safe"]) {
    const std::string name = c["strategy"].get<std::string>();
    md << "\n### " << name << " (" << c["provenance"].get<std::string>() << "): " << c["count"].get<int>()
       << " of 25 cells below r_safe\n\n| b \\ a |";
    for (double v : kGridSpeeds) md << " " << fmt(v, 1) << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < kGridSpeeds.size(); ++i) md << "---:|";
    md << "\n";
    for (double vb : kGridSpeeds) {
      md << "| " << fmt(vb, 1) << " |";
      for (double va : kGridSpeeds) {
        for (const auto& cell : grid["cells"]) {
          if (cell["strategy"] != name || cell["speed_a_mps"].get<double>() != va || cell["speed_b_mps"].get<double>() != vb)
            continue;
          const double d = cell["d_min_m"].get<double>();
          md << " " << (d < cell["r_safe_m"].get<double>() ? "**" + fmt(d, 1) + "**" : fmt(d, 1)) << " |";
        }
      }
      md << "\n";
    }
  }
  md << "\nBold: d_min < r_safe. Paper: DAPF 9 cells below r_safe, FFTC 10, ES 0.\n";
  if (grid.contains("no_avoidance_d_min_m")) {
    md << "\nWithout avoidance (`none`), d_min over the grid ranges " << fmt(grid["no_avoidance_d_min_m"]["min"], 1)
       << "-" << fmt(grid["no_avoidance_d_min_m"]["max"], 1) << " m.\n";
  }
  md << "\n## CPU per decision (Table 12)\n\n";
  if (j["cpu"].empty()) {
    md << "Not measured (--no-cpu).\n";
  } else {
    md << "| strategy | provenance | ns per decision (this machine, C++) | paper (MATLAB, us) |\n|---|---|---:|---:|\n";
    for (const auto& r : j["cpu"]) {
      md << "| " << r["strategy"].get<std::string>() << " | " << r["provenance"].get<std::string>() << " | "
         << fmt(r["ns_per_decision"], 0) << " | " << fmt(r["paper_matlab_us"], 1) << " |\n";
    }
    md << "\nMeasured by Google Benchmark `BM_Decide_<strategy>` (bench/bench_strategies.cpp) on the same recorded "
          "decision states (case 7 flown without avoidance, t = 0-30 s). " << j["cpu_context"].get<std::string>()
       << ". The paper's figures come from MATLAB on another machine: compare the ordering, not the ratio.\n";
  }
  md << "\n## Parameters\n\n";
  for (const auto& [name, params] : j["parameters"].items()) {
    md << "- `" << name << "`:";
    if (params.empty()) md << " the scenario's avoidance block (r_safe, c_r, mode, after_avoidance)";
    for (const auto& [k, v] : params.items()) md << " " << k << " = " << fmt(v, 4) << ";";
    md << "\n";
  }
  md << "\nWall time " << fmt(j["wall_time_s"], 1) << " s.\n";
  return md.str();
}

void compare(const CompareOptions& o, const std::string& command_line) {
  const auto start = std::chrono::steady_clock::now();
  fs::path scenario_path = o.scenario;
  if (scenario_path.empty()) {
    const fs::path dir = io::findPaperScenarios();
    if (dir.empty()) throw std::runtime_error("scenarios/paper not found above the current directory or the executable; pass --scenario");
    scenario_path = dir / "case7.yaml";
  }
  const io::LoadedScenario loaded = io::loadScenario(scenario_path);
  const sim::Scenario& case7 = loaded.scenario;
  if (case7.intruders.size() != 1) throw std::runtime_error(scenario_path.string() + ": compare needs case 7's one intruder");
  const double r_safe = case7.guidance.avoidance.r_safe_m;
  // Built first: a bad strategy name or parameter stops here, before anything is flown or written.
  for (const char* name : kCase7Strategies) (void)strategies::makeStrategy(name, io::strategyContext(case7));

  ojson j;
  j["command"] = command_line;
  j["scenario"] = scenario_path.string();
  j["r_safe_m"] = io::roundedJson(r_safe);
  j["turn_rate_limit_deg_s"] = io::roundedJson(radToDeg(case7.limits.turn_rate_max_rad_s));
  j["speed_limits_mps"] = {io::roundedJson(case7.limits.speed_min_mps), io::roundedJson(case7.limits.speed_max_mps)};
  j["return_tolerance_m"] = io::roundedJson(kReturnTolerance);

  ojson params = ojson::object();
  ojson rows = ojson::array();
  std::map<std::string, std::string> provenance;
  for (const char* name : kCase7Strategies) {
    OwnshipTrack track;
    Flown f = fly(case7, name, &track);
    provenance[name] = f.provenance;
    params[name] = paramsJson(f.params);
    rows.push_back(case7Row(case7, name, f, track));
  }
  j["case7"] = rows;

  ojson grid;
  grid["speeds_mps"] = ojson::array();
  for (double v : kGridSpeeds) grid["speeds_mps"].push_back(io::roundedJson(v));
  grid["construction"] =
      "case 7 with UAV(a)'s and UAV(b)'s initial velocity vectors rescaled to the cell's speeds (directions kept); "
      "positions, UAV(a)'s planned heading rate, UAV(b)'s unknown acceleration, r_safe, c_r, limits and duration are "
      "case 7's";
  ojson cells = ojson::array();
  ojson below = ojson::array();
  double none_min = std::numeric_limits<double>::infinity(), none_max = 0.0;
  for (double va : kGridSpeeds) {
    for (double vb : kGridSpeeds) {
      const double d = fly(gridScenario(case7, va, vb), "none", nullptr).run.metrics.d_min_m;
      none_min = std::min(none_min, d);
      none_max = std::max(none_max, d);
    }
  }
  for (const char* name : kAvoiding) {
    int count = 0;
    for (double vb : kGridSpeeds) {
      for (double va : kGridSpeeds) {
        const Flown f = fly(gridScenario(case7, va, vb), name, nullptr);
        ojson cell;
        cell["strategy"] = name;
        cell["speed_a_mps"] = io::roundedJson(va);
        cell["speed_b_mps"] = io::roundedJson(vb);
        cell["d_min_m"] = io::roundedJson(f.run.metrics.d_min_m);
        cell["r_safe_m"] = io::roundedJson(r_safe);
        cell["provenance"] = provenance[name];
        if (f.run.metrics.d_min_m < r_safe) ++count;
        cells.push_back(cell);
      }
    }
    below.push_back({{"strategy", name}, {"provenance", provenance[name]}, {"count", count}});
  }
  grid["cells"] = cells;
  grid["below_r_safe"] = below;
  grid["no_avoidance_d_min_m"] = {{"min", io::roundedJson(none_min)}, {"max", io::roundedJson(none_max)}};
  j["grid"] = grid;

  std::string cpu_context = "not measured";
  j["cpu"] = ojson::array();
  if (!o.skip_cpu) {
    j["cpu"] = runCpu(findBench(o.bench), cpu_context);
    for (auto& r : j["cpu"]) r["provenance"] = provenance[r["strategy"].get<std::string>()];
  }
  j["cpu_context"] = cpu_context;
  j["parameters"] = params;
  j["wall_time_s"] = io::roundedJson(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());

  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw std::runtime_error(o.out + ": cannot create the directory: " + ec.message());
  const std::string md = markdown(j);
  {
    std::ofstream f(fs::path(o.out) / "compare.json", std::ios::binary | std::ios::trunc);
    f << io::dumpJson(j);
    if (!f) throw std::runtime_error(o.out + "/compare.json: cannot write");
  }
  {
    std::ofstream f(fs::path(o.out) / "compare.md", std::ios::binary | std::ios::trunc);
    f << md;
    if (!f) throw std::runtime_error(o.out + "/compare.md: cannot write");
  }
  std::cout << md << "\nwrote " << o.out << "/compare.json and " << o.out << "/compare.md\n";
}

const CommandRegistrar reg{50, [](CLI::App& root) {
  auto opts = std::make_shared<CompareOptions>();
  CLI::App* sub = root.add_subcommand(
      "compare", "Case 7, the speed grid (Tables 9-11) and CPU per decision (Table 12) for es, fftc, dapf, orca, mvp, none");
  sub->add_option("--out", opts->out, "Output directory")->capture_default_str();
  sub->add_option("--scenario", opts->scenario, "Case 7 scenario (default: scenarios/paper/case7.yaml)");
  sub->add_option("--bench", opts->bench, "deconflict_bench executable (default: next to this one)");
  sub->add_flag("--no-cpu", opts->skip_cpu, "Skip the CPU benchmarks (Table 12)");
  sub->footer("Example: deconflict compare --out build/compare");
  sub->callback([opts, sub] {
    std::string cmd = "deconflict compare";
    if (sub->count("--out") > 0) cmd += " --out " + opts->out;
    if (!opts->scenario.empty()) cmd += " --scenario " + opts->scenario;
    if (!opts->bench.empty()) cmd += " --bench " + opts->bench;
    if (opts->skip_cpu) cmd += " --no-cpu";
    compare(*opts, cmd);
  });
}};

}  // namespace
}  // namespace deconflict::app

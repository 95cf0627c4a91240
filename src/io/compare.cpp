// compare.json and compare.md of the comparison, and the CPU figures read from the benchmark executable.
#include <deconflict/io/compare.hpp>

#include <deconflict/eval/paper.hpp>
#include <deconflict/io/format.hpp>

#include <array>
#include <cctype>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace deconflict::io {

namespace {
using ojson = nlohmann::ordered_json;
namespace fs = std::filesystem;

ojson optional(const std::optional<double>& x) { return x ? roundedJson(*x) : ojson(nullptr); }
std::string provenance(const eval::CompareResult& r, std::string_view strategy) {
  return std::string(strategies::toString(r.provenanceOf(strategy)));
}

std::string fmt(const ojson& j, int decimals) {
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  return tableCell(j, decimals);
}
std::string fmt(double x, int decimals) { return tableCell(ojson(x), decimals); }

// A parameter as it is: a flag true / false, a count as an integer, a double with the digits it has (at most six
// significant, as many as compare.json rounds to for these magnitudes), never "150.0000" for 150.
std::string parameterText(const ojson& v) {
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (!v.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
  return buf;
}

ojson case7Json(const eval::Case7Row& c) {
  ojson row;
  row["strategy"] = c.strategy;
  row["provenance"] = std::string(strategies::toString(c.provenance));
  row["d_min_minus_r_safe_m"] = roundedJson(c.d_min_minus_r_safe_m);
  row["avoidance_duration_s"] = optional(c.avoidance_duration_s);
  row["returned_to_plan"] = c.returned_to_plan;
  row["return_time_s"] = optional(c.return_time_s);
  row["max_turn_rate_deg_s"] = roundedJson(radToDeg(c.avoidance_turn_rate_requested_max_rad_s));
  row["speed_min_mps"] = roundedJson(c.speed_min_mps);
  row["speed_max_mps"] = roundedJson(c.speed_max_mps);
  row["max_path_deviation_m"] = roundedJson(c.max_path_deviation_m);
  // Beside the fields: what was flown (the model caps it at the limit) and the run's own checks.
  row["max_turn_rate_flown_deg_s"] = roundedJson(radToDeg(c.turn_rate_flown_max_rad_s));
  row["max_turn_rate_requested_run_deg_s"] = roundedJson(radToDeg(c.turn_rate_requested_max_rad_s));
  row["d_min_m"] = roundedJson(c.d_min_m);
  row["t_d_min_s"] = roundedJson(c.t_d_min_s);
  row["episodes"] = c.episodes;
  row["commands_within_limits"] = c.commands_within_limits;
  return row;
}

ojson gridJson(const eval::CompareResult& r) {
  ojson grid;
  grid["speeds_mps"] = ojson::array();
  for (double v : eval::kGridSpeedsMps) grid["speeds_mps"].push_back(roundedJson(v));
  grid["construction"] = std::string(eval::kGridConstruction);
  ojson cells = ojson::array();
  for (const eval::GridCell& c : r.grid) {
    ojson cell;
    cell["strategy"] = c.strategy;
    cell["speed_a_mps"] = roundedJson(c.speed_a_mps);
    cell["speed_b_mps"] = roundedJson(c.speed_b_mps);
    cell["d_min_m"] = roundedJson(c.d_min_m);
    cell["r_safe_m"] = roundedJson(r.r_safe_m);
    cell["provenance"] = provenance(r, c.strategy);
    cells.push_back(cell);
  }
  ojson below = ojson::array();
  for (std::size_t i = 0; i < r.grid_strategies_flown; ++i) {
    const std::string& name = r.grid_strategies[i];
    below.push_back({{"strategy", name}, {"provenance", provenance(r, name)}, {"count", r.cellsBelowRSafe(name)}});
  }
  grid["cells"] = cells;
  grid["below_r_safe"] = below;
  if (r.none_grid_flown)
    grid["no_avoidance_d_min_m"] = {{"min", roundedJson(r.none_d_min_min_m)}, {"max", roundedJson(r.none_d_min_max_m)}};
  return grid;
}

ojson cpuJson(const eval::CompareResult& r) {
  ojson rows = ojson::array();
  for (const eval::CpuRow& c : r.cpu) {
    ojson row;
    row["strategy"] = c.strategy;
    row["benchmark"] = c.benchmark;
    row["ns_per_decision"] = c.time ? roundedJson(c.time->ns_per_decision) : ojson(nullptr);
    if (c.time) row["iterations"] = c.time->iterations;
    row["paper_matlab_us"] = optional(c.paper_matlab_us);
    row["provenance"] = provenance(r, c.strategy);
    rows.push_back(row);
  }
  return rows;
}

std::string joined(const ojson& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n.get<std::string>();
  return s;
}

// What an interrupted comparison flew, in words: "case 7 for 2 of 7 strategies (es, es-robust); the grid not flown".
std::string doneText(const ojson& done) {
  const std::size_t asked = done["of"].size();
  std::size_t avoiding = 0;
  for (const auto& n : done["of"]) avoiding += n.get<std::string>() != "none" ? 1 : 0;
  const auto& case7 = done["case7"];
  std::string s = "case 7 flown for " + std::to_string(case7.size()) + " of " + std::to_string(asked) + " strategies" +
                  (case7.empty() ? "" : " (" + joined(case7) + ")");
  if (!done["no_avoidance_grid"].get<bool>()) return s + "; the grid not flown";
  s += "; the grid flown without avoidance and for " + std::to_string(done["grid"].size()) + " of " +
       std::to_string(avoiding) + " avoiding strategies";
  return done["grid"].empty() ? s : s + " (" + joined(done["grid"]) + ")";
}

// A strategy as the paper names it: "es" is ES.
std::string paperName(const std::string& strategy) {
  std::string s = strategy;
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The paper's own figures, in its words, beside ours.
std::string figure11Line() {
  std::string dmin, avoidance, returns;
  for (const eval::Figure11Row& f : eval::figure11Rows()) {
    const std::string sep = dmin.empty() ? "" : ", ";
    dmin += sep + paperName(f.strategy) + " " + fmt(f.d_min_minus_r_safe_m, 1) + " m";
    avoidance += sep + fmt(f.avoidance_s, 0) + " s";
    if (f.returns_to_plan) returns += (returns.empty() ? "" : ", ") + paperName(f.strategy);
  }
  return "Paper (Fig. 11): d_min - r_safe " + dmin + "; avoidance " + avoidance + "; only " + returns +
         " returns to its plan.\n";
}

std::string gridCountLine() {
  std::string counts;
  for (const eval::GridCountRow& g : eval::gridCountRows()) {
    const bool first = counts.empty();
    counts += (first ? "" : ", ") + paperName(g.strategy) + " " + std::to_string(g.cells_below_r_safe) +
              (first ? " cells below r_safe" : "");
  }
  return "\nBold: d_min < r_safe. Paper: " + counts + ".\n";
}
}  // namespace

ojson compareJson(const eval::CompareResult& r, const std::string& command, const std::string& scenario,
                  double wall_time_s) {
  ojson j;
  j["command"] = command;
  j["scenario"] = scenario;
  if (!r.complete()) {
    // Only when interrupted: a complete comparison keeps its bytes.
    j["complete"] = false;
    ojson done;
    done["of"] = r.strategies;
    ojson case7 = ojson::array();
    for (const eval::Case7Row& c : r.case7) case7.push_back(c.strategy);
    done["case7"] = case7;
    done["no_avoidance_grid"] = r.none_grid_flown;
    ojson grid = ojson::array();
    for (std::size_t i = 0; i < r.grid_strategies_flown; ++i) grid.push_back(r.grid_strategies[i]);
    done["grid"] = grid;
    done["cpu"] = !r.cpu.empty();
    j["done"] = done;
    j["incomplete"] = doneText(done);
  }
  j["r_safe_m"] = roundedJson(r.r_safe_m);
  j["turn_rate_limit_deg_s"] = roundedJson(radToDeg(r.turn_rate_limit_rad_s));
  j["speed_limits_mps"] = {roundedJson(r.speed_min_mps), roundedJson(r.speed_max_mps)};
  j["return_tolerance_m"] = roundedJson(eval::kReturnToleranceM);
  ojson rows = ojson::array();
  for (const eval::Case7Row& c : r.case7) rows.push_back(case7Json(c));
  j["case7"] = rows;
  j["grid"] = gridJson(r);
  j["cpu"] = cpuJson(r);
  j["cpu_context"] = r.cpu_context;
  ojson params = ojson::object();
  for (const auto& [name, list] : r.parameters) params[name] = parametersJson(list, ParameterTypes::kKept);
  j["parameters"] = params;
  j["wall_time_s"] = roundedJson(wall_time_s);
  return j;
}

std::string compareMarkdown(const ojson& j) {
  std::ostringstream md;
  md << "# deconflict compare\n\n";
  md << "Command: `" << j["command"].get<std::string>() << "`. Scenario: `" << j["scenario"].get<std::string>()
     << "`, r_safe " << fmt(j["r_safe_m"], 0) << " m. FFTC and DAPF are **reconstructed** (our derivation; the "
     << "sources' bodies could not be read); ORCA, MVP and ES are **published** algorithms, in our code; es-robust is "
     << "**ours** (docs/robust.md). "
     << "Provenance is in every row.\n\n";
  if (!j.value("complete", true)) {
    md << "**Incomplete**: interrupted; " << j["incomplete"].get<std::string>()
       << ". The tables below hold only what was flown; `deconflict compare` again flies it all.\n\n";
  }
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
  md << "\n" << figure11Line();
  md << "\n## Grid (Tables 9-11): d_min (m), UAV(b) speed down, UAV(a) speed across\n";
  const auto& grid = j["grid"];
  for (const auto& c : grid["below_r_safe"]) {
    const std::string name = c["strategy"].get<std::string>();
    md << "\n### " << name << " (" << c["provenance"].get<std::string>() << "): " << c["count"].get<int>()
       << " of 25 cells below r_safe\n\n| b \\ a |";
    for (double v : eval::kGridSpeedsMps) md << " " << fmt(v, 1) << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < std::size(eval::kGridSpeedsMps); ++i) md << "---:|";
    md << "\n";
    for (double vb : eval::kGridSpeedsMps) {
      md << "| " << fmt(vb, 1) << " |";
      for (double va : eval::kGridSpeedsMps) {
        for (const auto& cell : grid["cells"]) {
          if (cell["strategy"].get<std::string>() != name || cell["speed_a_mps"].get<double>() != va || cell["speed_b_mps"].get<double>() != vb)
            continue;
          const double d = cell["d_min_m"].get<double>();
          md << " " << (d < cell["r_safe_m"].get<double>() ? "**" + fmt(d, 1) + "**" : fmt(d, 1)) << " |";
        }
      }
      md << "\n";
    }
  }
  md << gridCountLine();
  if (grid.contains("no_avoidance_d_min_m")) {
    md << "\nWithout avoidance (`none`), d_min over the grid ranges " << fmt(grid["no_avoidance_d_min_m"]["min"], 1)
       << "-" << fmt(grid["no_avoidance_d_min_m"]["max"], 1) << " m.\n";
  }
  md << "\n## CPU per decision (Table 12)\n\n";
  if (j["cpu"].empty()) {
    const std::string why = j["cpu_context"].get<std::string>();
    md << (why == "not measured" ? std::string("Not measured (--no-cpu).\n") : "Not measured: " + why + ".\n");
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
    for (const auto& [k, v] : params.items()) md << " " << k << " = " << parameterText(v) << ";";
    md << "\n";
  }
  md << "\nWall time " << fmt(j["wall_time_s"], 1) << " s.\n";
  return md.str();
}

std::string writeCompare(const ojson& compare, const fs::path& out_dir) {
  createDirectories(out_dir);
  const std::string md = compareMarkdown(compare);
  writeText(out_dir / "compare.json", dumpJson(compare));
  writeText(out_dir / "compare.md", md);
  return md;
}

fs::path findBench(const fs::path& option) {
  if (!option.empty()) return option;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path sibling = exe.parent_path() / "deconflict_bench";
    if (fs::exists(sibling, ec)) return sibling;
  }
  return {};
}

eval::BenchmarkTimes runDecisionBenchmarks(const fs::path& bench) {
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
  eval::BenchmarkTimes out;
  if (j.contains("context")) {
    const auto& c = j["context"];
    std::ostringstream s;
    s << c.value("num_cpus", 0) << " CPUs at " << c.value("mhz_per_cpu", 0) << " MHz, "
      << c.value("library_build_type", std::string("?")) << " benchmark library, " << c.value("date", std::string(""));
    out.context = s.str();
  }
  for (const auto& b : j["benchmarks"]) {
    const std::string unit = b.value("time_unit", std::string("ns"));
    const double scale = unit == "ns" ? 1.0 : unit == "us" ? 1e3 : unit == "ms" ? 1e6 : 1e9;
    out.by_name[b.value("name", std::string())] = {b["cpu_time"].get<double>() * scale,
                                                   b.value("iterations", std::int64_t{0})};
  }
  return out;
}

}  // namespace deconflict::io

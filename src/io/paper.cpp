// The paper reproduction: the seven cases of section VIII and Table 8, paper figures beside measured ones.
// Only the paper's figures are written here; every measured value comes from the simulation.
#include <deconflict/io.hpp>

#include "detail.hpp"

#include <cstdio>
#include <system_error>

namespace deconflict::io {

namespace {
using ojson = nlohmann::ordered_json;

ojson optional(const std::optional<double>& x) { return x ? roundedJson(*x) : ojson(nullptr); }
std::optional<double> optionalTime(double x) { return x < 0.0 ? std::nullopt : std::optional<double>(x); }

/// What the paper's tables compare: the first avoidance episode of a run (the whole run when it has none).
struct Measured {
  std::optional<double> d_min_minus_r_safe_m;
  std::optional<double> t_d_min_s;
  std::optional<double> avoidance_duration_s;
  std::optional<double> recovery_duration_s;
};

Measured firstEpisode(const sim::RunMetrics& m, double r_safe_m) {
  Measured out;
  if (m.episodes.empty()) {
    out.d_min_minus_r_safe_m = m.d_min_m - r_safe_m;
    out.t_d_min_s = m.t_d_min_s;
    return out;
  }
  const sim::Episode& e = m.episodes.front();
  out.d_min_minus_r_safe_m = e.d_min_m - r_safe_m;
  out.t_d_min_s = e.t_d_min_s;
  out.avoidance_duration_s = optionalTime(e.avoidanceDuration());
  out.recovery_duration_s = optionalTime(e.recoveryDuration());
  return out;
}

std::string diff(const ojson& measured, const ojson& paper, int decimals) {
  if (!measured.is_number() || !paper.is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.*f", decimals, measured.get<double>() - paper.get<double>());
  return buf;
}

std::string markdown(const ojson& j) {
  std::string md = "# deconflict: the paper's cases, paper versus measured\n\n";
  md += "Measured values are those of the first avoidance episode. diff = measured - paper.\n\n";
  md += "| case | d_min - r_safe paper (m) | measured (m) | diff (m) | t_d_min paper (s) | measured (s) | diff (s) "
        "| avoidance paper (s) | measured (s) | diff (s) | recovery paper (s) | measured (s) | diff (s) "
        "| loss of separation | within limits | no avoidance d_min - r_safe (m) |\n";
  md += "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|:---:|---:|\n";
  for (const ojson& c : j["cases"]) {
    const ojson& p = c["paper"];
    const ojson& m = c["measured"];
    md += "| " + std::to_string(c["case"].get<int>());
    for (const char* key : {"d_min_minus_r_safe_m", "t_d_min_s", "avoidance_duration_s", "recovery_duration_s"}) {
      const int decimals = std::string(key) == "d_min_minus_r_safe_m" ? 1 : 2;
      md += " | " + tableCell(p[key], decimals) + " | " + tableCell(m[key], 2) + " | " + diff(m[key], p[key], 2);
    }
    md += std::string(" | ") + (m["loss_of_separation"].get<bool>() ? "yes" : "no") + " | " +
          (m["commands_within_limits"].get<bool>() ? "yes" : "no") + " | " +
          tableCell(m["no_avoidance_d_min_minus_r_safe_m"], 2) + " |\n";
  }
  md += "\n## Table 8: case 2, d_min - r_safe (m) for several r_safe and c_r\n\n";
  md += "| r_safe (m) | c_r | paper (m) | measured (m) | diff (m) |\n";
  md += "|---:|---:|---:|---:|---:|\n";
  for (const ojson& r : j["table8"]) {
    md += "| " + tableCell(r["r_safe_m"], 2) + " | " + tableCell(r["c_r"], 2) + " | " + tableCell(r["paper_m"], 2) + " | " +
          tableCell(r["measured_m"], 2) + " | " + diff(r["measured_m"], r["paper_m"], 2) + " |\n";
  }
  return md;
}
}  // namespace

const std::vector<PaperCase>& paperCases() {
  // Section VIII of the paper: (d_min - r_safe, t_d_min, avoidance time, recovery time). Case 7 gives no time
  // of closest approach and no recovery time.
  static const std::vector<PaperCase> cases = {
      {1, "case1.yaml", {46.2, 27.0, 20.0, 33.0}},
      {2, "case2.yaml", {2.0, 25.0, 12.0, 42.0}},
      {3, "case3.yaml", {3.7, 30.0, 14.0, 38.0}},
      {4, "case4.yaml", {4.5, 32.0, 32.0, 48.0}},
      {5, "case5.yaml", {24.9, 28.0, 28.0, 28.0}},
      {6, "case6.yaml", {1.3, 256.0, 257.0, 237.0}},
      {7, "case7.yaml", {46.2, std::nullopt, 19.0, std::nullopt}},
  };
  return cases;
}

const std::vector<Table8Row>& table8Rows() {
  // Table 8: case 2 flown with five r_safe (0.1 to 0.5 nautical miles) and two c_r.
  static const std::vector<Table8Row> rows = {
      {185.32, 0.01, -2.12}, {370.64, 0.01, -0.02}, {555.96, 0.01, 2.07}, {741.28, 0.01, 3.70}, {926.60, 0.01, 5.08},
      {185.32, 0.03, 1.54},  {370.64, 0.03, 7.06},  {555.96, 0.03, 12.63}, {741.28, 0.03, 18.02}, {926.60, 0.03, 23.85},
  };
  return rows;
}

PaperResult runPaper(const std::filesystem::path& scenarios_dir, const std::filesystem::path& out_dir) {
  // Load every file first: a bad one stops the run before anything is simulated or written.
  std::vector<LoadedScenario> loaded;
  for (const PaperCase& c : paperCases()) loaded.push_back(loadScenario(scenarios_dir / c.file));

  ojson cases = ojson::array();
  for (std::size_t i = 0; i < loaded.size(); ++i) {
    const PaperCase& c = paperCases()[i];
    const RunOutputs run = runScenario(loaded[i], "es", out_dir / ("case" + std::to_string(c.number)));
    const double r_safe = loaded[i].scenario.guidance.avoidance.r_safe_m;
    const Measured m = firstEpisode(run.run.metrics, r_safe);
    ojson paper;
    paper["d_min_minus_r_safe_m"] = optional(c.paper.d_min_minus_r_safe_m);
    paper["t_d_min_s"] = optional(c.paper.t_d_min_s);
    paper["avoidance_duration_s"] = optional(c.paper.avoidance_duration_s);
    paper["recovery_duration_s"] = optional(c.paper.recovery_duration_s);
    ojson measured;
    measured["d_min_minus_r_safe_m"] = optional(m.d_min_minus_r_safe_m);
    measured["t_d_min_s"] = optional(m.t_d_min_s);
    measured["avoidance_duration_s"] = optional(m.avoidance_duration_s);
    measured["recovery_duration_s"] = optional(m.recovery_duration_s);
    measured["loss_of_separation"] = run.run.metrics.loss_of_separation;
    measured["commands_within_limits"] = run.run.metrics.commands_within_limits;
    measured["no_avoidance_d_min_minus_r_safe_m"] = roundedJson(run.no_avoidance.metrics.d_min_m - r_safe);
    ojson entry;
    entry["case"] = c.number;
    entry["paper"] = paper;
    entry["measured"] = measured;
    cases.push_back(entry);
  }

  const LoadedScenario& case2 = loaded[1];
  ojson table8 = ojson::array();
  for (const Table8Row& row : table8Rows()) {
    LoadedScenario variant = case2;
    variant.scenario.guidance.avoidance.r_safe_m = row.r_safe_m;
    variant.scenario.guidance.avoidance.c_r = row.c_r;
    variant.scenario.validate();
    auto es = strategies::makeStrategy("es", strategyContext(variant.scenario));
    const sim::RunResult r = sim::simulate(variant.scenario, *es, nullptr);
    ojson entry;
    entry["r_safe_m"] = row.r_safe_m;
    entry["c_r"] = row.c_r;
    entry["paper_m"] = row.paper_m;
    entry["measured_m"] = optional(firstEpisode(r.metrics, row.r_safe_m).d_min_minus_r_safe_m);
    table8.push_back(entry);
  }

  PaperResult result;
  result.json["cases"] = cases;
  result.json["table8"] = table8;
  result.markdown = markdown(result.json);
  return result;
}

void writePaperOutputs(const PaperResult& result, const std::filesystem::path& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir.string() + ": cannot create the directory: " + ec.message());
  writeText(out_dir / "paper.json", dumpJson(result.json));
  writeText(out_dir / "paper.md", result.markdown);
}

std::filesystem::path findPaperScenarios() {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> starts;
  starts.push_back(fs::current_path(ec));
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) starts.push_back(exe.parent_path());
  for (fs::path dir : starts) {
    for (; !dir.empty(); dir = dir.parent_path()) {
      const fs::path candidate = dir / "scenarios" / "paper";
      if (fs::exists(candidate / "case1.yaml", ec)) return candidate;
      if (dir == dir.parent_path()) break;
    }
  }
  return {};
}

}  // namespace deconflict::io

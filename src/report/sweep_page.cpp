// The sweep and degrade pages (include/deconflict/report/sweep_page.hpp): summary.json as written, and the
// distributions binned from encounters.jsonl.
#include <deconflict/report/sweep_page.hpp>

#include <deconflict/io/output_dir.hpp>
#include <deconflict/io/trace_reader.hpp>
#include <deconflict/report/report.hpp>

#include "assets.hpp"
#include "render.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace deconflict::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

OutputKind outputKindOf(const fs::path& dir) {
  // io's reading of a directory's identity (output_dir.hpp), the one every command asks.
  const nlohmann::ordered_json identity = io::outputIdentity(dir);
  const std::string tool = identity.is_object() ? identity.value("tool", "") : std::string();
  if (tool == "deconflict run") {
    // A traffic flight's summary (io/traffic.hpp) counts pairs; a run's does not.
    const json summary = io::readJson(dir / "summary.json");
    return summary.is_object() && summary.contains("los_pairs") ? OutputKind::kTraffic : OutputKind::kRun;
  }
  if (tool == "deconflict sweep") return OutputKind::kSweep;
  if (tool == "deconflict paper") return OutputKind::kPaper;
  if (tool == "deconflict degrade") return OutputKind::kDegrade;
  if (tool == "deconflict compare") return OutputKind::kCompare;
  return OutputKind::kNone;
}

namespace {

// d_min / r_safe histograms: bins of kRatioBin up to kRatioMax, and one bin for everything beyond.
constexpr double kRatioBin = 0.02;
constexpr double kRatioMax = 3.0;
constexpr std::size_t kRatioBins = 150;
// Manoeuvre-cost histograms: kCostBins equal bins from 0 to the largest value of any strategy.
constexpr std::size_t kCostBins = 40;
// Points of the d_min scatter per strategy: every encounter lost by either and every one closer than none first
// (up to the cap, evenly thinned beyond), then the others evenly thinned to fill it.
constexpr std::size_t kScatterPoints = 4000;

const char* const kCostFields[] = {"path_deviation_m", "plan_offset_m", "time_off_plan_s", "extra_distance_m"};

struct Line {
  std::uint64_t index = 0;
  double r_safe_m = 0.0, d_min_m = 0.0;
  bool loss = false;
  double cost[std::size(kCostFields)] = {};
};

double numberAt(const json& j, const char* key, const fs::path& file, std::size_t line) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number())
    throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + key + ": expected a number");
  return it->get<double>();
}

// Evenly spread picks of `n` of `items`, in their order.
std::vector<std::size_t> thin(const std::vector<std::size_t>& items, std::size_t n) {
  if (items.size() <= n) return items;
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(items[i * items.size() / n]);
  return out;
}

json summaryOf(const fs::path& dir) {
  const fs::path file = dir / "summary.json";
  if (!isFile(file)) {
    throw std::runtime_error(dir.string() + " is a sweep stopped before its first summary: run `deconflict sweep "
                             "--resume " + dir.string() + "`, or stop it again, to have one");
  }
  const json j = io::readJson(file);
  for (const char* key : {"strategies", "per_strategy", "encounters_done"})
    if (!j.contains(key)) throw std::runtime_error(file.string() + ": " + key + ": missing");
  return j;
}

}  // namespace

json sweepPageData(const fs::path& dir, const fs::path& out_html) {
  const json summary = summaryOf(dir);
  const auto strategies = summary["strategies"].get<std::vector<std::string>>();
  const std::size_t count = strategies.size();
  const std::uint64_t done = summary["encounters_done"].get<std::uint64_t>();
  std::map<std::string, std::size_t> position;
  for (std::size_t k = 0; k < count; ++k) position[strategies[k]] = k;

  // The lines of the encounters the summary covers, by strategy and index.
  const fs::path jsonl = dir / "encounters.jsonl";
  std::ifstream in(jsonl);
  if (!in) throw std::runtime_error(jsonl.string() + ": cannot open");
  std::vector<std::vector<Line>> lines(count, std::vector<Line>(done));
  std::vector<std::vector<bool>> seen(count, std::vector<bool>(done, false));
  std::string text;
  for (std::size_t n = 1; std::getline(in, text); ++n) {
    const json j = json::parse(text, nullptr, false);
    if (!j.is_object()) throw std::runtime_error(jsonl.string() + ":" + std::to_string(n) + ": not a JSON object");
    const auto s = j.find("strategy");
    if (s == j.end() || !s->is_string() || !position.count(s->get<std::string>()))
      throw std::runtime_error(jsonl.string() + ":" + std::to_string(n) + ": strategy: not one of the sweep's");
    const auto index = static_cast<std::uint64_t>(numberAt(j, "index", jsonl, n));
    if (index >= done) continue;  // beyond the summary (an interrupted sweep's last block)
    const std::size_t k = position[s->get<std::string>()];
    Line& l = lines[k][index];
    l.index = index;
    l.r_safe_m = numberAt(j, "r_safe_m", jsonl, n);
    l.d_min_m = numberAt(j, "d_min_m", jsonl, n);
    l.loss = j.value("loss_of_separation", false);
    for (std::size_t c = 0; c < std::size(kCostFields); ++c) l.cost[c] = numberAt(j, kCostFields[c], jsonl, n);
    seen[k][index] = true;
  }
  for (std::size_t k = 0; k < count; ++k)
    for (std::uint64_t i = 0; i < done; ++i)
      if (!seen[k][i])
        throw std::runtime_error(jsonl.string() + ": no line of encounter " + std::to_string(i) + " with " +
                                 strategies[k] + " (the summary counts " + std::to_string(done) + " encounters)");

  json page;
  page["kind"] = "sweep";
  page["dir"] = dir.string();
  page["summary"] = summary;

  json hist;
  hist["bin"] = kRatioBin;
  hist["max"] = kRatioMax;
  json counts = json::object();
  for (std::size_t k = 0; k < count; ++k) {
    std::vector<std::uint64_t> c(kRatioBins + 1, 0);
    for (const Line& l : lines[k]) {
      const double ratio = l.d_min_m / l.r_safe_m;
      const auto bin = ratio >= kRatioMax ? kRatioBins : static_cast<std::size_t>(std::floor(std::max(0.0, ratio) / kRatioBin));
      ++c[std::min(bin, kRatioBins)];
    }
    counts[strategies[k]] = c;
  }
  hist["counts"] = counts;
  page["d_min_over_r_safe"] = hist;

  json costs = json::array();
  for (std::size_t c = 0; c < std::size(kCostFields); ++c) {
    double top = 0.0;
    for (const auto& per : lines)
      for (const Line& l : per) top = std::max(top, l.cost[c]);
    const double width = top > 0.0 ? top / kCostBins : 1.0;
    json cj;
    cj["field"] = kCostFields[c];
    cj["bin"] = width;
    json cc = json::object();
    for (std::size_t k = 0; k < count; ++k) {
      std::vector<std::uint64_t> h(kCostBins, 0);
      for (const Line& l : lines[k]) ++h[std::min(kCostBins - 1, static_cast<std::size_t>(std::max(0.0, l.cost[c]) / width))];
      cc[strategies[k]] = h;
    }
    cj["counts"] = cc;
    costs.push_back(cj);
  }
  page["costs"] = costs;

  // Encounter by encounter against none, when it was flown.
  json scatter = json::object();
  if (position.count("none")) {
    const std::vector<Line>& none = lines[position["none"]];
    for (std::size_t k = 0; k < count; ++k) {
      if (strategies[k] == "none") continue;
      std::vector<std::size_t> notable, rest;
      for (std::size_t i = 0; i < done; ++i) {
        const Line& l = lines[k][i];
        (l.loss || none[i].loss || l.d_min_m < none[i].d_min_m ? notable : rest).push_back(i);
      }
      std::vector<std::size_t> shown = thin(notable, kScatterPoints);
      const std::vector<std::size_t> others = thin(rest, kScatterPoints - shown.size());
      shown.insert(shown.end(), others.begin(), others.end());
      std::sort(shown.begin(), shown.end());
      json sj;
      std::vector<double> x, y;
      std::vector<std::uint64_t> index;
      std::vector<std::string> kind;
      for (std::size_t i : shown) {
        x.push_back(none[i].d_min_m);
        y.push_back(lines[k][i].d_min_m);
        index.push_back(i);
        const bool lost = lines[k][i].loss, ref = none[i].loss;
        kind.push_back(lost && ref ? "both" : lost ? "induced" : ref ? "resolved" : "neither");
      }
      sj["none_d_min_m"] = x;
      sj["d_min_m"] = y;
      sj["index"] = index;
      sj["kind"] = kind;
      sj["shown"] = shown.size();
      sj["of"] = done;
      sj["notable"] = notable.size();
      scatter[strategies[k]] = sj;
    }
  }
  page["scatter"] = scatter;

  // Reports that `replay --report` wrote into the sweep's directory, for the worst encounters.
  json replays = json::object();
  const fs::path base = out_html.has_parent_path() ? out_html.parent_path() : fs::path(".");
  for (const auto& s : summary["per_strategy"]) {
    for (const auto& w : s.value("worst", json::array())) {
      const std::string key = std::to_string(w["index"].get<std::uint64_t>()) + "-" + s["strategy"].get<std::string>();
      const fs::path report = dir / ("replay-" + key) / "report.html";
      if (isFile(report)) replays[key] = fs::relative(report, base).generic_string();
    }
  }
  page["replays"] = replays;
  return page;
}

void writeSweepReport(const fs::path& dir, const fs::path& out_html, const std::string& title) {
  json page = sweepPageData(dir, out_html);
  const std::string t = title.empty() ? "deconflict sweep: " + dir.filename().string() : title;
  page["title"] = t;
  writePage(out_html, renderPage({assets::kSweepHtml, assets::kSweepCss, assets::kSweepJs}, page, t));
}

void writeDegradeReport(const json& degrade, const fs::path& out_html, const std::string& title) {
  json page;
  page["kind"] = "degrade";
  page["title"] = title;
  page["degrade"] = degrade;
  writePage(out_html, renderPage({assets::kSweepHtml, assets::kSweepCss, assets::kSweepJs}, page, title));
}

void writeDegradeDirectoryReport(const fs::path& dir, const fs::path& out_html, const std::string& title) {
  const json degrade = io::readJson(dir / "degrade.json");
  if (!degrade.is_object() || !degrade.contains("levels") || !degrade.contains("results"))
    throw std::runtime_error((dir / "degrade.json").string() + ": levels, results: missing");
  writeDegradeReport(degrade, out_html,
                     title.empty() ? "deconflict: loss of separation as the world gets harder" : title);
}

}  // namespace deconflict::report

// Writing reports: the HTML template filled with the embedded CSS, Plotly, data and page script.
#include <deconflict/report/report.hpp>

#include "assets.hpp"
#include "page_data.hpp"
#include "render.hpp"
#include "trace.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace deconflict::report {

namespace {
// The page's fillers: only a build with Plotly to embed renders a page (renderPage).
#if DECONFLICT_HAVE_PLOTLY
std::string escapeHtml(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Inside <script>, only "</script" (and "<!--" followed by "<script") can end the element early; the HTML tokenizer
// matches the tag's name without regard to case. The text is copied a run at a time between the "</" found (Plotly
// alone is 3.6 MB, copied for every page: character by character it was a tenth of a 60-encounter degrade's
// instructions).
std::string escapeScript(std::string_view js) {
  std::string out;
  out.reserve(js.size());
  const auto closes = [&](std::size_t at) {
    constexpr std::string_view kTag = "script";
    if (js.size() - at < kTag.size()) return false;
    for (std::size_t j = 0; j < kTag.size(); ++j) {
      const char c = js[at + j];
      if ((c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c) != kTag[j]) return false;
    }
    return true;
  };
  std::size_t from = 0;
  for (std::size_t at = js.find("</"); at != std::string_view::npos; at = js.find("</", at + 2)) {
    if (!closes(at + 2)) continue;
    out.append(js.substr(from, at - from));
    out += "<\\/";
    from = at + 2;
  }
  out.append(js.substr(from));
  return out;
}

// The template's markers are found before anything is inserted, so inserted text can never be taken for a marker.
std::string fillTemplate(std::string_view tpl, const std::vector<std::pair<std::string_view, std::string_view>>& fills) {
  std::string out;
  std::size_t from = 0;
  std::vector<std::pair<std::size_t, std::size_t>> hits;  // (position, fill index)
  for (std::size_t i = 0; i < fills.size(); ++i) {
    std::size_t count = 0;
    for (auto at = tpl.find(fills[i].first); at != std::string_view::npos; at = tpl.find(fills[i].first, at + 1)) {
      hits.emplace_back(at, i);
      ++count;
    }
    if (count == 0) throw std::logic_error("report template lacks " + std::string(fills[i].first));
  }
  std::sort(hits.begin(), hits.end());
  for (const auto& [at, i] : hits) {
    out.append(tpl.substr(from, at - from));
    out.append(fills[i].second);
    from = at + fills[i].first.size();
  }
  out.append(tpl.substr(from));
  return out;
}
#endif
}  // namespace

std::string renderPage(const Page& page, const nlohmann::json& data, const std::string& title) {
#if DECONFLICT_HAVE_PLOTLY
  // '<' appears in JSON only inside strings, where \u003c means the same; the data can then never close its element.
  nlohmann::json exact = data;
  exactInBrowser(exact);
  const std::string json = exact.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string escaped;
  escaped.reserve(json.size() + json.size() / 64);
  for (const char c : json) {
    if (c == '<') escaped += "\\u003c";
    else escaped += c;
  }
  const std::string safe_title = escapeHtml(title);
  const std::string plotly = escapeScript(assets::kPlotlyJs);
  const std::string script = escapeScript(page.script);
  const std::string snapshot = escapeScript(page.snapshot);
  const std::string common = escapeScript(assets::kPageJs);
  std::vector<std::pair<std::string_view, std::string_view>> fills = {{"<!--DECONFLICT:TITLE-->", safe_title},
                                                                      {"/*DECONFLICT:CSS*/", page.css},
                                                                      {"/*DECONFLICT:PLOTLY*/", plotly},
                                                                      {"/*DECONFLICT:PAGE*/", common},
                                                                      {"DECONFLICT:DATA", escaped},
                                                                      {"/*DECONFLICT:SCRIPT*/", script}};
  if (!page.snapshot.empty()) fills.emplace_back("/*DECONFLICT:SNAPSHOT*/", snapshot);
  // Every page's head is one file (web/page_head.html), in place of the template's first line; then the fills.
  return fillTemplate(fillTemplate(page.html, {{"<!--DECONFLICT:HEAD-->\n", assets::kPageHeadHtml}}), fills);
#else
  (void)page;
  (void)data;
  (void)title;
  throw std::runtime_error(
      "this build of deconflict has no Plotly to embed: run scripts/install-deps.sh (npm ci), then reconfigure and rebuild");
#endif
}

std::string renderHtml(const nlohmann::json& data, const std::string& title) {
  return renderPage({assets::kTemplateHtml, assets::kReportCss, assets::kReportJs, assets::kSnapshotJs}, data, title);
}

void writePage(const std::filesystem::path& path, const std::string& bytes) {
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) throw std::runtime_error(path.parent_path().string() + ": cannot create the directory: " + ec.message());
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  out << bytes;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": could not write");
}

void writeReport(const std::vector<std::filesystem::path>& run_dirs, const std::filesystem::path& out_html,
                 const ReportOptions& options) {
  if (run_dirs.empty()) throw std::runtime_error("report: no run directory given");
  if (options.max_points_per_trace < 2)
    throw std::runtime_error("report: max_points_per_trace must be >= 2, got " +
                             std::to_string(options.max_points_per_trace));
  std::vector<Run> runs;
  for (const auto& dir : run_dirs) runs.push_back(readRun(dir));
  const nlohmann::json paper = options.paper_json.empty() ? nlohmann::json(nullptr) : io::readJson(options.paper_json);
  writePage(out_html, renderHtml(pageData(runs, options, paper), options.title));
}

std::vector<std::filesystem::path> paperRunDirs(const std::filesystem::path& paper_dir) {
  const auto json_path = paper_dir / "paper.json";
  const nlohmann::json paper = io::readJson(json_path);
  const auto cases = paper.is_object() ? paper.find("cases") : paper.end();
  if (!paper.is_object() || cases == paper.end() || !cases->is_array())
    throw std::runtime_error(json_path.string() + ": cases: expected a list of cases");
  std::vector<std::filesystem::path> dirs;
  for (std::size_t i = 0; i < cases->size(); ++i) {
    const auto& c = (*cases)[i];
    if (!c.is_object() || !c.contains("case") || !c["case"].is_number_integer())
      throw std::runtime_error(json_path.string() + ": cases[" + std::to_string(i) + "].case: expected a whole number");
    const auto dir = paper_dir / ("case" + std::to_string(c["case"].get<long long>()));
    std::error_code ec;
    if (std::filesystem::exists(dir / "summary.json", ec)) dirs.push_back(dir);
  }
  if (dirs.empty())
    throw std::runtime_error(json_path.string() + ": no case directory (caseN/summary.json) beside it");
  return dirs;
}

void writeCompareReport(const nlohmann::json& compare, const std::filesystem::path& out_html, const std::string& title) {
  // As the degrade page: the run pages' data with no run, and the comparison for the page script to draw.
  nlohmann::json page = pageData({}, ReportOptions{}, nullptr);
  // An interrupted comparison says so where the page is named (its tables hold only what was flown).
  std::string shown = title;
  const auto complete = compare.is_object() ? compare.find("complete") : compare.end();
  const auto incomplete = compare.is_object() ? compare.find("incomplete") : compare.end();
  if (complete != compare.end() && complete->is_boolean() && !complete->get<bool>())
    shown += " (INCOMPLETE" + (incomplete != compare.end() && incomplete->is_string() ? ": " + incomplete->get<std::string>() : "") + ")";
  page["title"] = shown;
  page["compare"] = compare;
  writePage(out_html, renderHtml(page, shown));
}

void writePaperReport(const std::filesystem::path& paper_dir, const std::filesystem::path& out_html,
                      ReportOptions options) {
  options.paper_json = paper_dir / "paper.json";
  if (options.title.empty() || options.title == ReportOptions{}.title) options.title = "deconflict: the paper's cases";
  writeReport(paperRunDirs(paper_dir), out_html, options);
}

}  // namespace deconflict::report

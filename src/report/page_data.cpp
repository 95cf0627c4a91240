// The page's data: decimated series for the plots and, from the full-resolution trace, the phase intervals, the
// events and the closest approaches. Everything the page shows is computed here, so the script only draws.
#include "page_data.hpp"

#include "decimate.hpp"

#include <deconflict/io/bands_csv.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

namespace deconflict::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kMaxEventsPerRun = 300;  // a chattering run must not turn the table into the trace

std::optional<double> number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

std::string text(const nlohmann::json& j, const char* key, const std::string& fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

// The last component of a run directory, "out/case1/" and "out/case1" alike.
std::string runName(const std::filesystem::path& dir) {
  std::filesystem::path p = dir.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

// Plot data needs no more digits than the eye or the hover box can use; fewer digits keep long runs small.
double roundTo(double v, int decimals) {
  if (!std::isfinite(v)) return kNaN;
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0" in the page
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// NaN is written as null, which Plotly draws as a gap.
nlohmann::json column(const std::vector<double>& values, const std::vector<std::size_t>& idx, int decimals) {
  bool any = false;
  auto out = nlohmann::json::array();
  out.get_ref<nlohmann::json::array_t&>().reserve(idx.size());
  for (const auto k : idx) {
    const double v = k < values.size() ? roundTo(values[k], decimals) : kNaN;
    any = any || std::isfinite(v);
    out.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
  }
  return any ? out : nlohmann::json(nullptr);  // a column empty everywhere (e.g. an old trace) is left out
}

nlohmann::json codes(const std::vector<std::uint8_t>& values, const std::vector<std::size_t>& idx) {
  auto out = nlohmann::json::array();
  for (const auto k : idx) out.push_back(k < values.size() ? values[k] : 0);
  return out;
}

std::size_t nearestIndex(const std::vector<double>& t, double time) {
  const auto it = std::lower_bound(t.begin(), t.end(), time);
  if (it == t.begin()) return 0;
  if (it == t.end()) return t.size() - 1;
  const auto k = static_cast<std::size_t>(it - t.begin());
  return (t[k] - time < time - t[k - 1]) ? k : k - 1;
}

std::string word(Cat c, std::uint8_t code) {
  const auto& vocab = kVocabulary[static_cast<std::size_t>(c)];
  return code < vocab.size() ? std::string(vocab[code]) : "?";
}

nlohmann::json event(double t, const std::string& kind, const std::string& what) {
  return {{"t_s", roundTo(t, 3)}, {"kind", kind}, {"text", what}};
}

// The ownship's phase as intervals [start_s, end_s): the page shades its time plots with them.
nlohmann::json phaseIntervals(const Track& own) {
  auto out = nlohmann::json::array();
  const auto& t = own[Col::t];
  const auto& phase = own[Cat::phase];
  std::size_t begin = 0;
  for (std::size_t k = 1; k <= own.size(); ++k) {
    if (k == own.size() || phase[k] != phase[begin]) {
      const double end = k == own.size() ? t.back() : t[k];
      out.push_back({{"phase", word(Cat::phase, phase[begin])}, {"start_s", roundTo(t[begin], 3)},
                     {"end_s", roundTo(end, 3)}});
      begin = k;
    }
  }
  return out;
}

// The ownship's overall alert level (trace.csv's alert_level) as intervals [start_s, end_s), from the full-resolution
// trace; none when the trace has no such column (a run older than the alert monitor).
nlohmann::json alertLevelIntervals(const Track& own) {
  auto out = nlohmann::json::array();
  const auto& t = own[Col::t];
  const auto& level = own[Col::alert_level];
  if (level.empty() || std::none_of(level.begin(), level.end(), [](double v) { return std::isfinite(v); })) return out;
  auto at = [&](std::size_t k) { return std::isfinite(level[k]) ? static_cast<int>(level[k]) : 0; };
  std::size_t begin = 0;
  for (std::size_t k = 1; k <= own.size(); ++k) {
    if (k == own.size() || at(k) != at(begin)) {
      const double end = k == own.size() ? t.back() : t[k];
      out.push_back({{"level", at(begin)}, {"start_s", roundTo(t[begin], 3)}, {"end_s", roundTo(end, 3)}});
      begin = k;
    }
  }
  return out;
}

// bands.csv (run --bands) as the page draws it: the kinematic bands when the file has them (what the airframe can
// fly), else the instantaneous ones; per decision its time, the track (deg) and vertical-speed (m/s) bands as
// [lower, upper, region], and the ownship's track and vertical speed then (the trace's sample at that time).
nlohmann::json bandsData(const Run& run) {
  const std::filesystem::path file = run.dir / "bands.csv";
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return nullptr;
  const std::vector<io::BandsCsvRow> rows = io::readBandsCsv(file);
  const bool kinematic = std::any_of(rows.begin(), rows.end(), [](const auto& r) { return r.manoeuvre == "kinematic"; });
  const std::string manoeuvre = kinematic ? "kinematic" : "instantaneous";
  const Track& own = run.trace.tracks.front();
  auto t = nlohmann::json::array(), direction = nlohmann::json::array(), vertical = nlohmann::json::array(),
       track = nlohmann::json::array(), vz = nlohmann::json::array();
  for (const io::BandsCsvRow& r : rows) {
    if (r.manoeuvre != manoeuvre) continue;
    if (t.empty() || t.back().get<double>() != roundTo(r.t_s, 3)) {
      t.push_back(roundTo(r.t_s, 3));
      direction.push_back(nlohmann::json::array());
      vertical.push_back(nlohmann::json::array());
      const std::size_t k = nearestIndex(own[Col::t], r.t_s);
      const double vx = own[Col::vx][k], vy = own[Col::vy][k];
      track.push_back(roundTo(radToDeg(std::atan2(vy, vx)), 2));
      vz.push_back(roundTo(own[Col::vz][k], 2));
    }
    const nlohmann::json band = {roundTo(r.lower, 3), roundTo(r.upper, 3), r.region};
    if (r.dimension == "horizontal_direction") direction.back().push_back(band);
    if (r.dimension == "vertical_speed") vertical.back().push_back(band);
  }
  return {{"manoeuvre", manoeuvre}, {"t", t}, {"horizontal_direction_deg", direction}, {"vertical_speed_mps", vertical},
          {"track_deg", track}, {"vertical_speed_now_mps", vz}};
}

// The text of the first alert at sample k: avoidance starts there unless the phase is something else already.
std::string alertText(const Track& own, std::size_t k) {
  const std::string phase = word(Cat::phase, own[Cat::phase][k]);
  return phase == "avoiding" ? "first alert, avoidance starts (mode " + word(Cat::mode, own[Cat::mode][k]) + ")"
                             : "first alert (phase " + phase + ")";
}

nlohmann::json events(const Run& run, const std::vector<std::vector<double>>& distances,
                      const std::vector<Approach>& approaches) {
  const Track& own = run.trace.tracks.front();
  const auto& t = own[Col::t];
  std::vector<nlohmann::json> out;
  const auto alert = firstAlertIndex(run);
  const std::string start = "start, phase " + word(Cat::phase, own[Cat::phase].front());
  if (alert == 0u) out.push_back(event(t.front(), "alert", start + "; " + alertText(own, 0)));
  else out.push_back(event(t.front(), "start", start));
  for (std::size_t k = 1; k < own.size(); ++k) {
    // All changes of one sample make one row: phase first, then recovery stage, mode and status.
    std::string what;
    std::string kind;
    for (std::size_t c = 0; c < kNumCats; ++c) {
      const auto cat = static_cast<Cat>(c);
      const auto before = own.cat[c][k - 1], now = own.cat[c][k];
      if (before == now) continue;
      const std::string name = cat == Cat::stage ? "recovery stage" : std::string(kCategoryNames[c]);
      if (kind.empty()) kind = std::string(kCategoryNames[c]);
      if (!what.empty()) what += "; ";
      what += name;
      what += ' ';
      what += word(cat, before);
      what += " \u2192 ";
      what += word(cat, now);
    }
    if (alert == k) {
      kind = "alert";
      what = alertText(own, k) + (what.empty() ? "" : ": " + what);
    }
    if (kind.empty()) continue;
    out.push_back(event(t[k], kind, what));
  }

  if (const auto r_safe = number(run.summary, "r_safe_m")) {
    for (std::size_t k = 0; k < own.size(); ++k) {
      std::optional<std::size_t> who;
      for (std::size_t i = 0; i < distances.size() && !who; ++i)
        if (distances[i][k] < *r_safe) who = i;
      if (who) {
        out.push_back(event(t[k], "los", "loss of separation: " + run.trace.tracks[*who + 1].id +
                                             " inside r_safe (" + fixed(*r_safe, 1) + " m)"));
        break;
      }
    }
  }

  for (const auto& a : approaches) {
    out.push_back(event(a.t_s, "dmin", "closest approach to " + run.trace.tracks[a.intruder + 1].id + ": " +
                                           fixed(a.distance_m, 2) + " m"));
  }
  out.push_back(event(t.back(), "end", "end of run"));
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a["t_s"].template get<double>() < b["t_s"].template get<double>();
  });

  auto result = nlohmann::json::object();
  result["omitted"] = out.size() > kMaxEventsPerRun ? out.size() - kMaxEventsPerRun : 0;
  if (out.size() > kMaxEventsPerRun) {
    // Keep the earliest changes and the end, which the reader of the table looks for.
    const auto last = out.back();
    out.resize(kMaxEventsPerRun - 1);
    out.push_back(last);
  }
  result["list"] = out;
  return result;
}

}  // namespace

void exactInBrowser(nlohmann::json& j) {
  // 2^53: above it a double, which is all a browser's JSON.parse gives, no longer holds every integer.
  constexpr std::uint64_t kExactLimit = std::uint64_t{1} << 53;
  if (j.is_object()) {
    for (auto& [key, value] : j.items()) {
      if (key == "seed" && value.is_number_integer()) value = value.dump();
      else exactInBrowser(value);
    }
  } else if (j.is_array()) {
    for (auto& value : j) exactInBrowser(value);
  } else if (j.is_number_unsigned()) {
    if (j.get<std::uint64_t>() > kExactLimit) j = j.dump();
  } else if (j.is_number_integer()) {
    const std::int64_t v = j.get<std::int64_t>();
    if (v > static_cast<std::int64_t>(kExactLimit) || v < -static_cast<std::int64_t>(kExactLimit)) j = j.dump();
  }
}

std::optional<std::size_t> firstAlertIndex(const Run& run) {
  const Track& own = run.trace.tracks.front();
  if (own.size() == 0) return std::nullopt;
  const auto flight = run.summary.find("flight");
  if (flight != run.summary.end() && flight->is_object() && flight->contains("first_alert_s")) {
    const auto at = number(*flight, "first_alert_s");
    if (!at) return std::nullopt;  // null: the strategy never alerted
    return nearestIndex(own[Col::t], *at);
  }
  const auto& phase = own[Cat::phase];
  for (std::size_t k = 0; k < own.size(); ++k)
    if (word(Cat::phase, phase[k]) != "nominal") return k;
  return std::nullopt;
}

CommandChecks commandChecks(const Run& run) {
  CommandChecks out;
  const Track& own = run.trace.tracks.front();
  const auto limits = run.summary.find("limits");
  const auto t_sam = number(run.summary, "t_sam_s");
  if (limits == run.summary.end() || !limits->is_object() || !t_sam || !(*t_sam > 0.0) || own.size() == 0) return out;
  // A decision is taken every t_sam from t = 0 up to, not at, the end (summary.json's "decisions" counts them);
  // the trace's times have four decimals, so a sample is at a decision within half a millisecond.
  constexpr double kTimeTolerance_s = 5e-4;
  // The trace's angles have four decimals too: a request at the limit is not beyond it.
  constexpr double kAngleTolerance_deg = 1e-3;
  const auto bank_max = number(*limits, "bank_max_deg");
  const auto climb_max = number(*limits, "climb_max_deg");
  const auto dive_max = number(*limits, "dive_max_deg");
  const auto turn_max = number(*limits, "turn_rate_max_deg_s");
  const auto& t = own[Col::t];
  const double end = t.back();
  auto beyond = [&](Col c, std::size_t k, std::optional<double> upper, std::optional<double> lower) {
    const double v = own[c][k];
    if (!std::isfinite(v)) return false;
    return (upper && v > *upper + kAngleTolerance_deg) || (lower && v < -*lower - kAngleTolerance_deg);
  };
  double last_decision = -1.0;
  for (std::size_t k = 0; k < own.size(); ++k) {
    const double steps = std::round(t[k] / *t_sam);
    if (std::abs(t[k] - steps * *t_sam) > kTimeTolerance_s || t[k] >= end - kTimeTolerance_s) continue;
    if (t[k] - last_decision < kTimeTolerance_s) continue;  // the same instant twice (never in a trace; be sure)
    last_decision = t[k];
    ++out.decisions;
    if (beyond(Col::bank_cmd_req, k, bank_max, bank_max)) ++out.bank_beyond_limit;
    if (beyond(Col::elevation_cmd_req, k, climb_max, dive_max)) ++out.elevation_beyond_limit;
    if (beyond(Col::turn_rate_cmd_req, k, turn_max, turn_max)) ++out.turn_rate_beyond_limit;
  }
  return out;
}

std::vector<std::vector<double>> intruderDistances(const Trace& trace) {
  const Track& own = trace.tracks.front();
  std::vector<std::vector<double>> out;
  for (std::size_t i = 1; i < trace.tracks.size(); ++i) {
    const Track& b = trace.tracks[i];
    std::vector<double> d(own.size(), kNaN);
    for (std::size_t k = 0; k < own.size() && k < b.size(); ++k) {
      const double recorded = b[Col::distance][k];
      if (std::isfinite(recorded)) {
        d[k] = recorded;
        continue;
      }
      const double dx = b[Col::x][k] - own[Col::x][k], dy = b[Col::y][k] - own[Col::y][k],
                   dz = b[Col::z][k] - own[Col::z][k];
      d[k] = std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    out.push_back(std::move(d));
  }
  return out;
}

std::vector<Approach> closestApproaches(const Trace& trace, const std::vector<std::vector<double>>& distances) {
  std::vector<Approach> out;
  const auto& t = trace.tracks.front()[Col::t];
  for (std::size_t i = 0; i < distances.size(); ++i) {
    Approach a{i, 0, std::numeric_limits<double>::infinity(), t.front()};
    for (std::size_t k = 0; k < distances[i].size(); ++k) {
      if (distances[i][k] < a.distance_m) {
        a.distance_m = distances[i][k];
        a.index = k;
      }
    }
    if (std::isfinite(a.distance_m)) {
      a.t_s = t[a.index];
      out.push_back(a);
    }
  }
  return out;
}

std::vector<std::size_t> phaseChangeIndices(const Track& own) {
  std::vector<std::size_t> out;
  const auto& phase = own[Cat::phase];
  for (std::size_t k = 1; k < own.size(); ++k) {
    if (phase[k] != phase[k - 1]) {
      out.push_back(k - 1);
      out.push_back(k);
    }
  }
  return out;
}

std::vector<std::size_t> otherChangeIndices(const Track& own) {
  std::vector<std::size_t> out;
  const auto& phase = own[Cat::phase];
  for (std::size_t k = 1; k < own.size(); ++k) {
    if (phase[k] != phase[k - 1]) continue;
    for (std::size_t c = 0; c < kNumCats; ++c) {
      if (own.cat[c][k] != own.cat[c][k - 1]) {
        out.push_back(k - 1);
        out.push_back(k);
        break;
      }
    }
  }
  return out;
}

nlohmann::json runData(const Run& run, const ReportOptions& options) {
  const Trace& trace = run.trace;
  const Track& own = trace.tracks.front();
  const auto& t = own[Col::t];
  const auto distances = intruderDistances(trace);
  const auto approaches = closestApproaches(trace, distances);

  // The closest approach overall: the intruder the summary names (by id) at the summary's time, since the summary
  // is the authority; else the smallest distance found in the trace.
  std::optional<std::size_t> dmin_intruder;
  const std::string dmin_id = text(run.summary, "d_min_intruder", "");
  for (std::size_t i = 1; i < trace.tracks.size() && !dmin_id.empty(); ++i)
    if (trace.tracks[i].id == dmin_id) dmin_intruder = i - 1;
  if (!dmin_intruder && !approaches.empty()) {
    dmin_intruder = std::min_element(approaches.begin(), approaches.end(), [](const auto& a, const auto& b) {
                      return a.distance_m < b.distance_m;
                    })->intruder;
  }
  std::optional<std::size_t> dmin_index;
  if (dmin_intruder) {
    if (const auto td = number(run.summary, "t_d_min_s")) {
      dmin_index = nearestIndex(t, *td);
    } else {
      for (const auto& a : approaches)
        if (a.intruder == *dmin_intruder) dmin_index = a.index;
    }
  }

  std::vector<std::size_t> must = phaseChangeIndices(own);
  for (const auto& a : approaches) must.push_back(a.index);
  if (dmin_index) must.push_back(*dmin_index);
  const auto idx = decimateIndices(own.size(), must, otherChangeIndices(own), options.max_points_per_trace);

  nlohmann::json run_json;
  // The run directory's name only: a report is shared, and the path it was made under is nobody else's business.
  run_json["dir"] = runName(run.dir);
  run_json["strategy"] = text(run.summary, "strategy", "run");
  run_json["summary"] = run.summary;
  run_json["samples"] = own.size();
  run_json["plotted_samples"] = idx.size();
  run_json["t"] = column(t, idx, 3);

  // Only what the page draws or shows on hover: every column costs about 7 bytes per plotted sample.
  nlohmann::json o;
  o["id"] = own.id;
  static constexpr std::pair<Col, int> kOwnCols[] = {
      {Col::x, 1},         {Col::y, 1},           {Col::z, 1},      {Col::speed, 2},        {Col::heading, 2},
      {Col::elevation, 2}, {Col::bank, 2},        {Col::bank_cmd_req, 2}, {Col::bank_cmd, 2}, {Col::elevation_cmd_req, 2},
      {Col::elevation_cmd, 2}, {Col::plan_x, 1}, {Col::plan_y, 1}, {Col::plan_z, 1}};
  for (const auto& [c, decimals] : kOwnCols)
    o[std::string(kColumnNames[static_cast<std::size_t>(c)])] = column(own[c], idx, decimals);
  for (std::size_t c = 0; c < kNumCats; ++c) o[std::string(kCategoryNames[c])] = codes(own.cat[c], idx);
  run_json["ownship"] = o;
  run_json["phases"] = phaseIntervals(own);

  auto intruders = nlohmann::json::array();
  for (std::size_t i = 1; i < trace.tracks.size(); ++i) {
    const Track& b = trace.tracks[i];
    nlohmann::json j;
    j["id"] = b.id;
    for (const auto& [c, decimals] : {std::pair{Col::x, 1}, {Col::y, 1}, {Col::z, 1}})
      j[std::string(kColumnNames[static_cast<std::size_t>(c)])] = column(b[c], idx, decimals);
    j["distance_m"] = column(distances[i - 1], idx, 2);
    intruders.push_back(j);
  }
  run_json["intruders"] = intruders;

  auto minima = nlohmann::json::array();
  for (const auto& a : approaches)
    minima.push_back({{"intruder", a.intruder}, {"d_m", roundTo(a.distance_m, 3)}, {"t_s", roundTo(a.t_s, 3)}});
  run_json["minima"] = minima;

  if (dmin_index && dmin_intruder) {
    const std::size_t k = *dmin_index;
    const Track& b = trace.tracks[*dmin_intruder + 1];
    nlohmann::json d;
    d["intruder"] = *dmin_intruder;
    d["t_s"] = roundTo(t[k], 3);
    d["d_m"] = roundTo(number(run.summary, "d_min_m").value_or(distances[*dmin_intruder][k]), 3);
    d["ownship_m"] = {roundTo(own[Col::x][k], 2), roundTo(own[Col::y][k], 2), roundTo(own[Col::z][k], 2)};
    if (k < b.size()) d["intruder_m"] = {roundTo(b[Col::x][k], 2), roundTo(b[Col::y][k], 2), roundTo(b[Col::z][k], 2)};
    run_json["closest"] = d;
  }
  run_json["events"] = events(run, distances, approaches);
  const CommandChecks checks = commandChecks(run);
  run_json["requested_beyond_limits"] = {{"decisions", checks.decisions},
                                         {"bank_cmd", checks.bank_beyond_limit},
                                         {"elevation_cmd", checks.elevation_beyond_limit},
                                         {"turn_rate_cmd", checks.turn_rate_beyond_limit}};
  // What the strategy saw (reports.csv), beside the truth: every seen report of each UAV, at the decisions.
  if (!run.reports.empty()) {
    auto reports = nlohmann::json::array();
    for (const io::ReportTrack& r : run.reports) {
      std::vector<std::size_t> all(r.t_s.size());
      for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
      reports.push_back({{"uav", r.uav}, {"id", r.id}, {"t", column(r.t_s, all, 3)}, {"x_m", column(r.x_m, all, 1)},
                         {"y_m", column(r.y_m, all, 1)}, {"z_m", column(r.z_m, all, 1)},
                         {"report_time_s", column(r.report_time_s, all, 3)}, {"unseen", r.unseen}});
    }
    run_json["reports"] = reports;
  }
  if (!run.tracks.is_null()) run_json["tracks"] = run.tracks["intruders"];  // es-robust's beliefs against the truth
  run_json["alert_levels"] = alertLevelIntervals(own);
  if (nlohmann::json bands = bandsData(run); !bands.is_null()) run_json["bands"] = std::move(bands);
  return run_json;
}

nlohmann::json pageData(const std::vector<Run>& runs, const ReportOptions& options, const nlohmann::json& paper) {
  nlohmann::json page;
  page["title"] = options.title;
  page["paper"] = paper;
  page["vocabulary"] = nlohmann::json::object();
  for (std::size_t c = 0; c < kNumCats; ++c) {
    auto words = nlohmann::json::array();
    for (const auto w : kVocabulary[c]) words.push_back(std::string(w));
    page["vocabulary"][std::string(kCategoryNames[c])] = words;
  }
  std::vector<std::string> order;
  std::map<std::string, nlohmann::json> sections;
  for (const auto& run : runs) {
    const std::string scenario = text(run.summary, "scenario", runName(run.dir));
    if (!sections.count(scenario)) {
      order.push_back(scenario);
      sections[scenario] = {{"scenario", scenario},
                            {"description", text(run.summary, "description", "")},
                            {"runs", nlohmann::json::array()}};
    }
    sections[scenario]["runs"].push_back(runData(run, options));
  }
  auto list = nlohmann::json::array();
  for (const auto& s : order) {
    auto& section = sections[s];
    // Runs of one scenario are told apart by strategy; two runs of one strategy also by their directory.
    std::map<std::string, int> uses;
    for (const auto& r : section["runs"]) ++uses[r["strategy"].get<std::string>()];
    for (auto& r : section["runs"]) {
      const auto strategy = r["strategy"].get<std::string>();
      r["label"] = uses[strategy] > 1
                       ? strategy + " (" + r["dir"].get<std::string>() + ")"
                       : strategy;
    }
    list.push_back(std::move(section));
  }
  page["sections"] = list;
  return page;
}

}  // namespace deconflict::report

// The page of swarm runs (include/deconflict/report/swarm_page.hpp): the first run's trace decimated into frames of
// an animation, its losses and arrivals; every run's summary.json for the table and the plot against density.
#include <deconflict/report/swarm_page.hpp>

#include <deconflict/io/trace_reader.hpp>
#include <deconflict/report/sweep_page.hpp>

#include "assets.hpp"
#include "render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unordered_map>
#include <vector>

namespace deconflict::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxFrames = 600;
constexpr std::size_t kRatePoints = 200;
/// In conflict at a frame: closer than this many r_safe to another aircraft drawn.
constexpr double kConflictRSafe = 2.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

double numberIn(std::string_view field, const fs::path& csv, std::size_t line, const char* name) {
  const auto v = io::parseCsvNumber(field);
  if (!v) io::csvError(csv, line, std::string(name) + ": not a number: '" + std::string(field) + "'");
  return *v;
}

bool flagIn(std::string_view field, const fs::path& csv, std::size_t line, const char* name) {
  if (field == "0") return false;
  if (field == "1") return true;
  io::csvError(csv, line, std::string(name) + ": expected 0 or 1, got '" + std::string(field) + "'");
}

json summaryOf(const fs::path& dir) {
  const fs::path file = dir / "summary.json";
  const json j = io::readJson(file);
  for (const char* key : {"strategy", "aircraft", "r_safe_m", "los_pairs", "flight_hours", "simulated_s"})
    if (!j.is_object() || !j.contains(key)) throw std::runtime_error(file.string() + ": " + key + ": missing (not a swarm run)");
  return j;
}

struct Loss {
  std::string a, b, kind;
  double d_min_m = 0.0, t_d_min_s = 0.0, first_s = 0.0;
  bool nmac = false;
};

std::vector<Loss> readLosses(const fs::path& dir) {
  const fs::path csv = dir / "pairs.csv";
  std::vector<Loss> out;
  io::forEachCsvRow(csv, {"a", "b", "kind", "d_min_m", "t_d_min_s", "first_s", "nmac"},
                    [&](const std::vector<std::string_view>& f, std::size_t line) {
                      out.push_back({std::string(f[0]), std::string(f[1]), std::string(f[2]),
                                     numberIn(f[3], csv, line, "d_min_m"), numberIn(f[4], csv, line, "t_d_min_s"),
                                     numberIn(f[5], csv, line, "first_s"), flagIn(f[6], csv, line, "nmac")});
                    });
  return out;
}

struct Arrival {
  std::string id;
  bool equipped = false, has_destination = false, arrived = false;
  double arrival_s = kNaN, route_s = kNaN, ratio = kNaN, flight_s = kNaN;
};

std::vector<Arrival> readArrivals(const fs::path& dir) {
  const fs::path csv = dir / "arrivals.csv";
  if (!isFile(csv))
    throw std::runtime_error(csv.string() + ": missing (a swarm run before arrivals.csv was written: fly it again)");
  std::vector<Arrival> out;
  io::forEachCsvRow(csv, {"id", "equipped", "has_destination", "arrived", "arrival_s", "route_s", "arrival_ratio", "flight_s"},
                    [&](const std::vector<std::string_view>& f, std::size_t line) {
                      out.push_back({std::string(f[0]), flagIn(f[1], csv, line, "equipped"),
                                     flagIn(f[2], csv, line, "has_destination"), flagIn(f[3], csv, line, "arrived"),
                                     numberIn(f[4], csv, line, "arrival_s"), numberIn(f[5], csv, line, "route_s"),
                                     numberIn(f[6], csv, line, "arrival_ratio"), numberIn(f[7], csv, line, "flight_s")});
                    });
  return out;
}

char phaseCode(std::string_view phase) {
  if (phase.empty()) return '-';  // scripted
  if (phase == "nominal") return 'n';
  if (phase == "avoiding") return 'a';
  if (phase == "holding") return 'h';
  if (phase == "recovering") return 'r';
  return '?';
}

// The trace read once, in file order (every aircraft of a sample, then the next sample), keeping the samples due
// as frames and, for each loss, each aircraft's position at the sample nearest its closest approach.
struct Frames {
  std::vector<double> t;
  std::vector<std::string> ids;   // drawn aircraft, in trace order
  std::vector<int> equipped;
  std::vector<std::vector<double>> x, y, z;  // [frame][drawn aircraft], NaN where absent
  std::vector<std::string> phase;            // [frame], one code per drawn aircraft: n a h r (the phase), -
                                             // (scripted), x (arrived: flying on past its destination), ' ' absent
  std::size_t traced = 0, every = 1;         // aircraft in the trace; every k-th drawn
  double interval_s = 0.0;
  std::vector<std::array<double, 3>> at_a, at_b;  // per loss, NaN when an aircraft is not traced
};

Frames readFrames(const fs::path& dir, double simulated_s, const std::vector<Loss>& losses,
                  const std::vector<Arrival>& arrivals) {
  const fs::path csv = dir / "trace.csv";
  Frames fr;
  struct Row {
    double t, x, y, z;
    int number;
    std::string id, phase;
    bool equipped;
  };
  std::vector<Row> first;  // the first sample, until it is complete
  bool sized = false;
  std::unordered_map<int, std::size_t> slot;  // trace aircraft number -> drawn aircraft
  std::vector<double> arrived_at;             // per drawn aircraft, its arrival (infinite when none)
  std::unordered_map<int, std::vector<std::pair<std::size_t, int>>> loss_of;  // number -> (loss, side 0 a / 1 b)
  std::vector<std::array<double, 2>> best(losses.size(), {std::numeric_limits<double>::infinity(),
                                                          std::numeric_limits<double>::infinity()});
  const std::array<double, 3> nowhere{kNaN, kNaN, kNaN};
  fr.at_a.assign(losses.size(), nowhere);
  fr.at_b.assign(losses.size(), nowhere);
  double t_cur = kNaN, next_frame = -std::numeric_limits<double>::infinity();
  std::vector<double> cx, cy, cz;
  std::string cphase;
  bool cur_pushed = false;

  auto resetSample = [&] {
    std::fill(cx.begin(), cx.end(), kNaN);
    std::fill(cy.begin(), cy.end(), kNaN);
    std::fill(cz.begin(), cz.end(), kNaN);
    std::fill(cphase.begin(), cphase.end(), ' ');
    cur_pushed = false;
  };
  auto pushFrame = [&] {
    fr.t.push_back(t_cur);
    fr.x.push_back(cx);
    fr.y.push_back(cy);
    fr.z.push_back(cz);
    fr.phase.push_back(cphase);
    cur_pushed = true;
  };
  auto closeSample = [&](bool last) {
    if (std::isnan(t_cur)) return;
    if (t_cur >= next_frame - 1e-9) {
      pushFrame();
      next_frame = t_cur + fr.interval_s;
    } else if (last && !cur_pushed) {
      pushFrame();
    }
  };
  auto take = [&](const Row& r) {
    if (const auto l = loss_of.find(r.number); l != loss_of.end()) {
      for (const auto& [k, side] : l->second) {
        const double off = std::abs(r.t - losses[k].t_d_min_s);
        if (off < best[k][side]) {
          best[k][side] = off;
          (side == 0 ? fr.at_a : fr.at_b)[k] = {r.x, r.y, r.z};
        }
      }
    }
    const auto s = slot.find(r.number);
    if (s == slot.end()) return;
    cx[s->second] = r.x;
    cy[s->second] = r.y;
    cz[s->second] = r.z;
    cphase[s->second] = r.t >= arrived_at[s->second] ? 'x' : phaseCode(r.phase);
  };
  // Once the first sample is complete: which aircraft are drawn, how often a frame is taken, where each loss's
  // aircraft are.
  auto size = [&] {
    sized = true;
    fr.traced = first.size();
    const std::size_t n = std::max<std::size_t>(1, fr.traced);
    fr.every = (n * kMinFrames + kMaxFramePoints - 1) / kMaxFramePoints;
    fr.every = std::max<std::size_t>(1, fr.every);
    const std::size_t drawn = (n + fr.every - 1) / fr.every;
    const std::size_t frames = std::clamp<std::size_t>(kMaxFramePoints / std::max<std::size_t>(1, drawn), kMinFrames, kMaxFrames);
    fr.interval_s = simulated_s / static_cast<double>(frames - 1);
    std::unordered_map<std::string, int> number_of;
    std::unordered_map<std::string_view, double> arrival_of;
    for (const Arrival& r : arrivals)
      if (r.arrived) arrival_of.emplace(r.id, r.arrival_s);
    for (std::size_t i = 0; i < first.size(); ++i) {
      number_of.emplace(first[i].id, first[i].number);
      if (i % fr.every != 0) continue;
      slot.emplace(first[i].number, fr.ids.size());
      fr.ids.push_back(first[i].id);
      fr.equipped.push_back(first[i].equipped ? 1 : 0);
      const auto a = arrival_of.find(first[i].id);
      arrived_at.push_back(a == arrival_of.end() ? std::numeric_limits<double>::infinity() : a->second);
    }
    for (std::size_t k = 0; k < losses.size(); ++k) {
      if (const auto a = number_of.find(losses[k].a); a != number_of.end()) loss_of[a->second].push_back({k, 0});
      if (const auto b = number_of.find(losses[k].b); b != number_of.end()) loss_of[b->second].push_back({k, 1});
    }
    cx.assign(fr.ids.size(), kNaN);
    cy.assign(fr.ids.size(), kNaN);
    cz.assign(fr.ids.size(), kNaN);
    cphase.assign(fr.ids.size(), ' ');
    for (const Row& r : first) take(r);
    first.clear();
  };

  io::forEachCsvRow(csv, {"t_s", "aircraft", "id", "equipped", "x_m", "y_m", "z_m", "phase"},
                    [&](const std::vector<std::string_view>& f, std::size_t line) {
                      const double t = numberIn(f[0], csv, line, "t_s");
                      const double number = numberIn(f[1], csv, line, "aircraft");
                      if (!(number >= 0) || number != std::floor(number) || number > 1e9)
                        io::csvError(csv, line, "aircraft: expected a non-negative whole number");
                      Row r{t, numberIn(f[4], csv, line, "x_m"), numberIn(f[5], csv, line, "y_m"),
                            numberIn(f[6], csv, line, "z_m"), static_cast<int>(number), std::string(f[2]),
                            std::string(f[7]), flagIn(f[3], csv, line, "equipped")};
                      if (!std::isfinite(t)) io::csvError(csv, line, "t_s: expected a finite time");
                      if (!std::isnan(t_cur) && t < t_cur)
                        io::csvError(csv, line, "t_s: goes back in time (the trace is written sample by sample)");
                      if (t != t_cur) {
                        if (!sized && !std::isnan(t_cur)) size();
                        closeSample(false);
                        t_cur = t;
                        if (sized) resetSample();
                      }
                      if (!sized) first.push_back(std::move(r));
                      else take(r);
                    });
  if (std::isnan(t_cur)) throw std::runtime_error(csv.string() + ": no samples");
  if (!sized) size();
  closeSample(true);
  return fr;
}

// Per frame, the drawn aircraft within kConflictRSafe r_safe of another (in conflict) and within r_safe (losing):
// sweep and prune along x.
void conflicts(const Frames& fr, std::size_t k, double r_safe_m, std::vector<int>& in_conflict, std::vector<int>& losing) {
  const double range = kConflictRSafe * r_safe_m;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < fr.ids.size(); ++i)
    if (std::isfinite(fr.x[k][i]) && std::isfinite(fr.y[k][i]) && std::isfinite(fr.z[k][i])) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return fr.x[k][a] < fr.x[k][b] || (fr.x[k][a] == fr.x[k][b] && a < b);
  });
  std::vector<char> near(fr.ids.size(), 0), lost(fr.ids.size(), 0);
  for (std::size_t p = 0; p < order.size(); ++p) {
    const std::size_t i = order[p];
    for (std::size_t q = p + 1; q < order.size() && fr.x[k][order[q]] - fr.x[k][i] <= range; ++q) {
      const std::size_t j = order[q];
      const double dx = fr.x[k][j] - fr.x[k][i], dy = fr.y[k][j] - fr.y[k][i], dz = fr.z[k][j] - fr.z[k][i];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 <= range * range) near[i] = near[j] = 1;
      if (d2 < r_safe_m * r_safe_m) lost[i] = lost[j] = 1;
    }
  }
  in_conflict.clear();
  losing.clear();
  for (std::size_t i = 0; i < fr.ids.size(); ++i) {
    if (near[i]) in_conflict.push_back(static_cast<int>(i));
    if (lost[i]) losing.push_back(static_cast<int>(i));
  }
}

json metres(const std::vector<double>& v) {
  json out = json::array();
  for (const double x : v) out.push_back(std::isfinite(x) ? json(std::llround(x)) : json(nullptr));
  return out;
}

json orNull(double v, int decimals) {
  if (!std::isfinite(v)) return nullptr;
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

json animatedRun(const fs::path& dir, const json& summary) {
  const double r_safe = summary["r_safe_m"].get<double>();
  const double simulated_s = summary["simulated_s"].is_number() ? summary["simulated_s"].get<double>() : 0.0;
  const std::vector<Loss> losses = readLosses(dir);
  const std::vector<Arrival> arrivals = readArrivals(dir);
  const Frames fr = readFrames(dir, simulated_s, losses, arrivals);

  json a;
  a["dir"] = dir.string();
  a["r_safe_m"] = r_safe;
  a["conflict_m"] = kConflictRSafe * r_safe;
  a["traced"] = fr.traced;
  a["every"] = fr.every;
  // The frames' mean spacing (the samples are never closer than the trace's period).
  a["interval_s"] = fr.t.size() > 1 ? orNull((fr.t.back() - fr.t.front()) / static_cast<double>(fr.t.size() - 1), 3) : json(nullptr);
  a["ids"] = fr.ids;
  a["equipped"] = fr.equipped;
  json frames = json::array();
  std::vector<int> in_conflict, losing;
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (std::size_t k = 0; k < fr.t.size(); ++k) {
    conflicts(fr, k, r_safe, in_conflict, losing);
    // The view spans the aircraft still flying to their destinations (those that arrived fly on out of it).
    for (std::size_t i = 0; i < fr.ids.size(); ++i) {
      if (!std::isfinite(fr.x[k][i]) || !std::isfinite(fr.y[k][i]) || fr.phase[k][i] == 'x') continue;
      lo[0] = std::min(lo[0], fr.x[k][i]);
      hi[0] = std::max(hi[0], fr.x[k][i]);
      lo[1] = std::min(lo[1], fr.y[k][i]);
      hi[1] = std::max(hi[1], fr.y[k][i]);
    }
    frames.push_back({{"t_s", orNull(fr.t[k], 3)}, {"x", metres(fr.x[k])}, {"y", metres(fr.y[k])}, {"z", metres(fr.z[k])},
                      {"phase", fr.phase[k]}, {"conflict", in_conflict}, {"losing", losing}});
  }
  a["frames"] = frames;
  a["range_m"] = std::isfinite(lo[0]) ? json{{"x", {lo[0] - r_safe, hi[0] + r_safe}}, {"y", {lo[1] - r_safe, hi[1] + r_safe}}}
                                      : json(nullptr);

  // Every loss, where it happened (the midpoint of its pair at the trace sample nearest its closest approach).
  json lj = json::array();
  for (std::size_t k = 0; k < losses.size(); ++k) {
    const Loss& l = losses[k];
    const bool placed = std::isfinite(fr.at_a[k][0]) && std::isfinite(fr.at_b[k][0]);
    json p = {{"a", l.a}, {"b", l.b}, {"kind", l.kind}, {"d_min_m", orNull(l.d_min_m, 3)}, {"t_d_min_s", orNull(l.t_d_min_s, 3)},
              {"first_s", orNull(l.first_s, 3)}, {"nmac", l.nmac}};
    if (placed) {
      p["x_m"] = orNull(0.5 * (fr.at_a[k][0] + fr.at_b[k][0]), 1);
      p["y_m"] = orNull(0.5 * (fr.at_a[k][1] + fr.at_b[k][1]), 1);
      p["z_m"] = orNull(0.5 * (fr.at_a[k][2] + fr.at_b[k][2]), 1);
    }
    lj.push_back(p);
  }
  a["losses"] = lj;

  // Losses per flight hour as the run went on: the pairs with an equipped aircraft (summary.json's los_pairs) that
  // had lost separation by t, over the hours the equipped aircraft had flown by t (each to its arrival or the end).
  std::vector<double> flight_s;
  for (const Arrival& r : arrivals)
    if (r.equipped && std::isfinite(r.flight_s)) flight_s.push_back(r.flight_s);
  std::vector<double> first_s, nmac_s;
  for (const Loss& l : losses) {
    if (l.kind == "scripted-scripted") continue;
    first_s.push_back(l.first_s);
    if (l.nmac) nmac_s.push_back(l.first_s);
  }
  std::sort(first_s.begin(), first_s.end());
  std::sort(nmac_s.begin(), nmac_s.end());
  json rate = {{"t_s", json::array()}, {"flight_hours", json::array()}, {"los_pairs", json::array()},
               {"nmac_pairs", json::array()}, {"los_per_flight_hour", json::array()}};
  for (std::size_t i = 0; i <= kRatePoints; ++i) {
    const double t = simulated_s * static_cast<double>(i) / kRatePoints;
    double hours = 0.0;
    for (const double s : flight_s) hours += std::min(t, s);
    hours /= 3600.0;
    const auto by = [&](const std::vector<double>& v) {
      return static_cast<std::size_t>(std::upper_bound(v.begin(), v.end(), t) - v.begin());
    };
    const std::size_t n = i == kRatePoints ? first_s.size() : by(first_s);
    rate["t_s"].push_back(orNull(t, 3));
    rate["flight_hours"].push_back(orNull(hours, 6));
    rate["los_pairs"].push_back(n);
    rate["nmac_pairs"].push_back(i == kRatePoints ? nmac_s.size() : by(nmac_s));
    rate["los_per_flight_hour"].push_back(hours > 0.0 ? orNull(static_cast<double>(n) / hours, 6) : json(nullptr));
  }
  a["rate"] = rate;

  // The arrivals: every equipped aircraft with a route, arrived or not.
  json arr = {{"id", json::array()}, {"arrived", json::array()}, {"arrival_s", json::array()},
              {"route_s", json::array()}, {"arrival_ratio", json::array()}};
  for (const Arrival& r : arrivals) {
    if (!r.equipped || !r.has_destination) continue;
    arr["id"].push_back(r.id);
    arr["arrived"].push_back(r.arrived ? 1 : 0);
    arr["arrival_s"].push_back(orNull(r.arrival_s, 3));
    arr["route_s"].push_back(orNull(r.route_s, 3));
    arr["arrival_ratio"].push_back(orNull(r.ratio, 4));
  }
  a["arrivals"] = arr;
  return a;
}

// The workload's density when the run is a flows swarm, else NaN.
double densityOf(const json& summary) {
  const auto w = summary.find("workload");
  if (w == summary.end() || !w->is_object() || w->value("name", "") != "flows") return kNaN;
  const auto d = w->find("density_per_km3");
  return d != w->end() && d->is_number() ? d->get<double>() : kNaN;
}

// Per strategy, the runs pooled at each density (losses and flight hours summed), and where losses begin: the
// lowest density with a loss and the highest below it without one.
json densityStudy(const std::vector<json>& summaries) {
  std::map<std::string, std::map<double, std::pair<double, double>>> pooled;  // strategy -> density -> (los, hours)
  std::vector<std::string> order;
  for (const json& s : summaries) {
    const double d = densityOf(s);
    if (!std::isfinite(d)) continue;
    const std::string strategy = s["strategy"].get<std::string>();
    if (!pooled.count(strategy)) order.push_back(strategy);
    auto& cell = pooled[strategy][d];
    cell.first += s["los_pairs"].get<double>();
    cell.second += s["flight_hours"].is_number() ? s["flight_hours"].get<double>() : 0.0;
  }
  std::size_t densities = 0;
  for (const auto& [_, by] : pooled) densities = std::max(densities, by.size());
  json out = json::array();
  if (densities < 2) return out;
  for (const std::string& strategy : order) {
    json st = {{"strategy", strategy}, {"density_per_km3", json::array()}, {"los_pairs", json::array()},
               {"flight_hours", json::array()}, {"los_per_flight_hour", json::array()}};
    json below = nullptr, from = nullptr;
    for (const auto& [d, cell] : pooled[strategy]) {
      st["density_per_km3"].push_back(d);
      st["los_pairs"].push_back(static_cast<std::uint64_t>(cell.first));
      st["flight_hours"].push_back(orNull(cell.second, 6));
      st["los_per_flight_hour"].push_back(cell.second > 0.0 ? orNull(cell.first / cell.second, 6) : json(nullptr));
      if (from.is_null() && cell.first > 0) from = d;
      if (from.is_null() && cell.first == 0) below = d;
    }
    st["losses_from_density_per_km3"] = from;
    st["no_losses_at_density_per_km3"] = below;
    out.push_back(st);
  }
  return out;
}

}  // namespace

std::vector<fs::path> swarmRunDirs(const std::vector<fs::path>& dirs) {
  const auto isTraffic = [](const fs::path& d) { return outputKindOf(d) == OutputKind::kTraffic; };
  if (!dirs.empty() && std::all_of(dirs.begin(), dirs.end(), isTraffic)) return dirs;
  std::vector<fs::path> found;
  if (dirs.size() != 1 || outputKindOf(dirs.front()) != OutputKind::kNone) return found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dirs.front(), ec))
    if (entry.is_directory(ec) && isFile(entry.path() / "summary.json") && isTraffic(entry.path())) found.push_back(entry.path());
  std::sort(found.begin(), found.end());
  return found;
}

json swarmPageData(const std::vector<fs::path>& run_dirs) {
  if (run_dirs.empty()) throw std::runtime_error("report: no swarm run given");
  std::vector<json> summaries;
  json runs = json::array();
  for (const fs::path& dir : run_dirs) {
    summaries.push_back(summaryOf(dir));
    runs.push_back({{"dir", dir.string()}, {"summary", summaries.back()}});
  }
  json page;
  page["kind"] = "swarm";
  page["runs"] = runs;
  page["animated"] = animatedRun(run_dirs.front(), summaries.front());
  page["density"] = densityStudy(summaries);
  page["limits"] = {{"max_frame_points", kMaxFramePoints}, {"min_frames", kMinFrames}, {"max_frames", kMaxFrames},
                    {"conflict_r_safe", kConflictRSafe}};
  return page;
}

void writeSwarmReport(const std::vector<fs::path>& run_dirs, const fs::path& out_html, const std::string& title) {
  json page = swarmPageData(run_dirs);
  const json& first = page["runs"][0]["summary"];
  std::string t = title;
  if (t.empty()) {
    const std::string name = first.contains("workload") && first["workload"].is_object()
                                 ? first["workload"].value("name", "") : first.value("scenario", "");
    t = run_dirs.size() > 1 ? "deconflict swarms: " + std::to_string(run_dirs.size()) + " runs"
                            : "deconflict swarm: " + name + ", " + first["aircraft"].dump() + " aircraft, " +
                                  first["strategy"].get<std::string>();
  }
  page["title"] = t;
  // The sweep page's template and style, and the swarm page's own rules after it.
  const std::string css = std::string(assets::kSweepCss) + "\n" + std::string(assets::kSwarmCss);
  writePage(out_html, renderPage({assets::kSweepHtml, css, assets::kSwarmJs}, page, t));
}

}  // namespace deconflict::report

// DAIDALUS encounter files (.daa) in: io::loadDaa and the settings it is flown with (include/deconflict/io/daa.hpp).
// The text of the file (units, lines, columns, rows) is daa_format.cpp's, the parameters daa_conf.cpp's; here the
// rows become a scenario: grouped by time, the ownship chosen, traffic present over the times that list it, the
// wind and the uncertainties taken from their columns, everything in the scenario's frame.
#include <deconflict/io/daa.hpp>

#include "daa_conf.hpp"
#include "daa_format.hpp"
#include "detail.hpp"
#include "yaml_reader.hpp"

#include <GeographicLib/LocalCartesian.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::io {

namespace {

using detail::num;
using namespace daa;  // NOLINT: the format's vocabulary (Row, Layout, Column, ...) is this file's subject

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A .daa wind is flown as one constant vector (sim::Wind); the wind of every ownship record must agree with the
// first's to this, which is far above the rounding of DAIDALUS's 6-decimal columns (1e-6 kn, 1e-6 deg at 200 kn is
// 2e-6 m/s) and the turn of the local frame over an encounter (1.5 mrad at 10 km: 0.03 m/s in a 20 m/s wind), and
// far below a wind that changes (a gust).
constexpr double kWindAgreement_mps = 0.5;

// All rows of one time, in file order.
struct Time {
  double t_s = 0.0;
  std::vector<Row> rows;
  const Row* find(const std::string& name) const {
    const auto it = std::find_if(rows.begin(), rows.end(), [&](const Row& r) { return r.name == name; });
    return it == rows.end() ? nullptr : &*it;
  }
};

// Groups the rows (at least one) by time, refusing time going backwards and an aircraft twice at one time.
std::vector<Time> groupByTime(const std::string& file, const std::vector<Row>& rows, const Layout& layout) {
  const std::string& name_key = layout.columns[kName].label;
  const std::string& time_key = layout.columns[kTime].label;
  std::vector<Time> times;
  for (const Row& row : rows) {
    if (times.empty() || row.t_s > times.back().t_s) {
      times.push_back({row.t_s, {}});
    } else if (row.t_s < times.back().t_s) {
      throw ScenarioError(file, row.line, time_key,
                          num(row.t_s) + " s after " + num(times.back().t_s) + " s: time goes backwards");
    }
    if (const Row* other = times.back().find(row.name)) {
      throw ScenarioError(file, row.line, name_key,
                          "'" + row.name + "' is already at time " + num(row.t_s) + " s (line " +
                              std::to_string(other->line) + ")");
    }
    times.back().rows.push_back(row);
  }
  return times;
}

// The aircraft in the order of their first appearance (DAIDALUS's SequenceReader::buildActive).
std::vector<std::string> aircraftOf(const std::vector<Time>& times) {
  std::vector<std::string> names;
  for (const Time& t : times)
    for (const Row& r : t.rows)
      if (std::find(names.begin(), names.end(), r.name) == names.end()) names.push_back(r.name);
  return names;
}

// The states of the rows in the scenario frame: x east, y north, z up, in metres and m/s.
class Frame {
 public:
  Frame(const Layout& layout, const Row& origin) : layout_(layout), enu_(origin.value[0], origin.value[1], 0.0) {}

  TimedState state(const Row& row, double t0_s) const {
    TimedState s;
    s.t_s = row.t_s - t0_s;
    const auto& v = row.value;
    // trk is clockwise from true north (DAIDALUS's Velocity::mkTrkGsVs: v_x = gs sin trk, v_y = gs cos trk).
    const Vec3 velocity = layout_.track ? fromTrack(v[3], v[4], v[5]) : Vec3(v[3], v[4], v[5]);
    if (!layout_.geodetic) {
      s.position_m = Vec3(v[0], v[1], v[2]);
      s.velocity_mps = velocity;
      return s;
    }
    s.velocity_mps = toOrigin(row, velocity, &s.position_m);
    return s;
  }

  // The ownship's wind at a row: its ground velocity less its air velocity (heading, airspeed; DAIDALUS's
  // Daidalus::setOwnshipAirVelocity), horizontal, in the origin's frame.
  Vec3 wind(const Row& row) const {
    const Vec3 air = fromTrack(row.extra[kHeading], row.extra[kAirspeed], 0.0);
    const auto& v = row.value;
    const Vec3 ground = layout_.track ? fromTrack(v[3], v[4], 0.0) : Vec3(v[3], v[4], 0.0);
    return layout_.geodetic ? toOrigin(row, ground - air, nullptr) : Vec3(ground - air);
  }

  static Vec3 fromTrack(double track_deg, double speed_mps, double vertical_mps) {
    return {speed_mps * std::sin(degToRad(track_deg)), speed_mps * std::cos(degToRad(track_deg)), vertical_mps};
  }

 private:
  // A vector east-north-up at the row's aircraft, in the origin's frame (M of LocalCartesian::Forward); the row's
  // position there too when asked.
  Vec3 toOrigin(const Row& row, const Vec3& local, Vec3* position_m) const {
    std::vector<double> m(9);
    double x = 0.0, y = 0.0, z = 0.0;
    enu_.Forward(row.value[0], row.value[1], row.value[2], x, y, z, m);
    if (position_m) *position_m = Vec3(x, y, z);
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.data()) * local;
  }

  const Layout& layout_;
  GeographicLib::LocalCartesian enu_;
};

std::string scenarioName(const std::filesystem::path& path) {
  std::string name = path.stem().string();
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  return yaml::isIdentifier(name) ? name : "daa";
}

// The ownship flies its plan with the model's limits, which clip silently: a recorded state outside them is
// refused at its line rather than flown as something else. `air_velocity` is the record's less the wind.
void checkOwnshipLimits(const std::string& file, const Layout& layout, const Row& row, const Vec3& air_velocity,
                        const model::FixedWingLimits& lim) {
  const double speed = air_velocity.norm();
  if (speed < lim.speed_min_mps || speed > lim.speed_max_mps) {
    throw ScenarioError(file, row.line, layout.columns[layout.track ? kVy : kVx].label,
                        "ownship '" + row.name + "' speed " + num(speed) + " m/s is outside [" +
                            num(lim.speed_min_mps) + ", " + num(lim.speed_max_mps) +
                            "] m/s (limits.speed_min_mps, limits.speed_max_mps; --settings sets them)");
  }
  const double elevation = elevationOf(air_velocity);
  if (elevation > lim.climb_max_rad || -elevation > lim.dive_max_rad) {
    throw ScenarioError(file, row.line, layout.columns[kVz].label,
                        "ownship '" + row.name + "' elevation " + num(radToDeg(elevation)) + " deg is outside [-" +
                            num(radToDeg(lim.dive_max_rad)) + ", " + num(radToDeg(lim.climb_max_rad)) +
                            "] deg (limits.dive_max_deg, limits.climb_max_deg; --settings sets them)");
  }
}

// The wind the parameter lines give (DAIDALUS DAAGenerator's keys): wind_norm, with wind_to (where the air goes)
// or wind_from, both clockwise from true north. Consumed from `parameters`; nullopt without wind_norm.
std::optional<Vec3> windParameters(const std::string& file, std::vector<Parameter>& parameters) {
  const auto take = [&](std::string_view key) -> std::optional<Parameter> {
    const auto it = std::find_if(parameters.begin(), parameters.end(), [&](const Parameter& p) { return p.key == key; });
    if (it == parameters.end()) return std::nullopt;
    Parameter p = *it;
    parameters.erase(it);
    return p;
  };
  const std::optional<Parameter> norm = take("wind_norm"), to = take("wind_to"), from = take("wind_from");
  if (!norm) {
    if (to || from) {
      const Parameter& p = to ? *to : *from;
      throw ScenarioError(file, p.line, p.key, "a wind direction without wind_norm");
    }
    return std::nullopt;
  }
  if (to && from) throw ScenarioError(file, from->line, "wind_from", "both wind_to and wind_from: give one");
  if (!to && !from) throw ScenarioError(file, norm->line, "wind_norm", "needs wind_to or wind_from");
  const double speed = quantity(file, *norm, Kind::kSpeed, "[knot]");
  if (!(speed >= 0.0)) throw ScenarioError(file, norm->line, "wind_norm", "must be >= 0, got " + num(speed));
  const double to_deg = to ? quantity(file, *to, Kind::kAngle, "[deg]") : quantity(file, *from, Kind::kAngle, "[deg]") + 180.0;
  return Frame::fromTrack(to_deg, speed, 0.0);
}

// The parameter lines at the top of a .daa, then the header's index.
std::size_t preambleEnd(const std::vector<Line>& lines) {
  std::size_t k = 0;
  while (k < lines.size() && parameterOf(lines[k])) ++k;
  return k;
}

std::string listOf(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

bool isDaidalusConfiguration(const std::filesystem::path& path) {
  std::string ext = lower(path.extension().string());
  if (ext == ".conf") return true;
  if (ext == ".yaml" || ext == ".yml") return false;
  std::ifstream in(path, std::ios::binary);
  std::string text;
  while (std::getline(in, text)) {
    if (const auto hash = text.find('#'); hash != std::string::npos) text.resize(hash);
    if (trim(text).empty()) continue;
    return parameterOf(Line{0, std::string(trim(text))}).has_value();
  }
  return false;
}

void loadDaaSettings(const std::filesystem::path& path, DaaOptions& options) {
  const std::string file = path.string();
  if (isDaidalusConfiguration(path)) {
    DaaOptions out = options;
    const std::vector<std::string> unmapped = applyParameters(file, readParameters(file, readLines(file), true), out);
    if (!unmapped.empty()) out.warnings.push_back(unmappedWarning(file, unmapped));
    options = std::move(out);
    return;
  }
  const yaml::Reader r(file);
  const YAML::Node root = yaml::loadFile(file);
  const yaml::Value top{root, "", 1};
  if (!root.IsMap()) {
    r.fail(top, "expected a mapping of settings at the top level, got " + yaml::kindOf(root) +
                    " (a DAIDALUS configuration is read as one when its name ends in .conf)");
  }
  const yaml::Map m(r, top, {"avoidance", "limits", "t_sam_s", "dt_s", "strategy_params", "well_clear", "alerting"});
  DaaOptions out = options;
  if (auto* e = m.find("t_sam_s")) out.t_sam_s = r.positive(*e);
  if (auto* e = m.find("dt_s")) out.dt_s = r.positive(*e);
  yaml::checkTimeSteps(r, m, out.dt_s, out.t_sam_s);
  if (auto* e = m.find("limits")) yaml::readLimits(r, *e, out.limits);
  if (auto* e = m.find("avoidance")) yaml::readAvoidance(r, *e, out.guidance, false);
  yaml::completeGuidance(r, m.find("avoidance") ? *m.find("avoidance") : top, out.limits, out.t_sam_s, out.guidance);
  if (auto* e = m.find("strategy_params")) yaml::readStrategyParams(r, *e, out.strategy_params);
  if (auto* e = m.find("well_clear")) yaml::readWellClear(r, *e, out.well_clear, out.nmac);
  if (auto* e = m.find("alerting")) yaml::readAlerting(r, *e, out.alerting);
  options = std::move(out);
}

DaaOptions daaOptions(const DaaRunOptions& run) {
  DaaOptions options;
  if (!run.settings.empty()) loadDaaSettings(run.settings, options);
  if (run.r_safe_m) {
    if (!(*run.r_safe_m > 0.0 && std::isfinite(*run.r_safe_m)))
      throw std::invalid_argument("r_safe_m must be a finite number > 0, got " + num(*run.r_safe_m));
    if (!within(kSafetyRadiusBound, *run.r_safe_m))
      throw std::invalid_argument("r_safe_m: " + beyond(kSafetyRadiusBound, *run.r_safe_m));
    options.guidance.avoidance.r_safe_m = *run.r_safe_m;
  }
  if (run.c_r) {
    if (!(*run.c_r >= 0.0 && std::isfinite(*run.c_r)))
      throw std::invalid_argument("c_r must be a finite number >= 0, got " + num(*run.c_r));
    if (!within(kAlertFactorBound, *run.c_r)) throw std::invalid_argument("c_r: " + beyond(kAlertFactorBound, *run.c_r));
    options.guidance.avoidance.c_r = *run.c_r;
  }
  if (run.duration_s) {
    if (!(*run.duration_s > 0.0 && std::isfinite(*run.duration_s)))
      throw std::invalid_argument("duration_s must be a finite number > 0, got " + num(*run.duration_s));
    options.duration_s = run.duration_s;
  }
  options.ownship = run.ownship;
  options.replay_ownship = run.replay_ownship;
  return options;
}

bool isDaaFile(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".daa") return true;
  if (ext == ".yaml" || ext == ".yml") return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::string text;
  while (std::getline(in, text)) {
    if (const auto hash = text.find('#'); hash != std::string::npos) text.resize(hash);
    const std::string_view t = trim(text);
    if (t.empty()) continue;
    return isNamesRow(Line{0, std::string(t)});
  }
  return false;
}

LoadedScenario loadRunFile(const std::filesystem::path& path, const DaaRunOptions& options) {
  if (isDaaFile(path)) return loadDaa(path, daaOptions(options));
  if (options.any()) {
    throw std::invalid_argument(path.string() + ": settings, r_safe_m, c_r, ownship, duration_s and replay_ownship "
                                "are for .daa files; a scenario YAML gives its own (avoidance.r_safe_m, "
                                "avoidance.c_r, duration_s, ...)");
  }
  return loadScenario(path);
}

LoadedScenario loadDaa(const std::filesystem::path& path, const DaaOptions& given) {
  const std::string file = path.string();
  const std::vector<Line> lines = readLines(file);
  // Before the column names DAIDALUS reads "key = value" parameters; those that map onto ours are read as a .conf's.
  const std::size_t k = preambleEnd(lines);
  if (k == lines.size()) throw ScenarioError(file, 0, "header", "no row of column names");
  std::vector<Parameter> parameters = readParameters(file, {lines.begin(), lines.begin() + static_cast<long>(k)}, true);
  const std::optional<Vec3> wind_line = windParameters(file, parameters);
  DaaOptions options = given;
  const std::vector<std::string> unmapped = applyParameters(file, parameters, options);

  const Line& header = lines[k];
  if (k + 1 == lines.size()) throw ScenarioError(file, header.number, "units", "missing units row: nothing after the column names");
  const Layout layout = readLayout(file, header, lines[k + 1]);
  const std::string& name_key = layout.columns[kName].label;
  const std::string& time_key = layout.columns[kTime].label;

  std::vector<Row> rows;
  for (std::size_t i = k + 2; i < lines.size(); ++i)
    rows.push_back(readRow(file, lines[i], layout, rows.empty() ? std::string() : rows.back().name));
  if (rows.empty()) throw ScenarioError(file, lines[k + 1].number, time_key, "no data rows");
  const std::vector<Time> times = groupByTime(file, rows, layout);
  const std::vector<std::string> aircraft = aircraftOf(times);

  // The ownship: the one named, else the first aircraft of the file (DaidalusFileWalker: "by default ownship is the
  // first aircraft"). Its records must cover every time from its first to its last: a plan has no holes.
  const std::string own_id = options.ownship.empty() ? aircraft.front() : options.ownship;
  if (std::find(aircraft.begin(), aircraft.end(), own_id) == aircraft.end()) {
    throw ScenarioError(file, 0, "ownship", "no aircraft named '" + own_id + "' in the file (aircraft: " +
                                                listOf(aircraft) + ")");
  }
  std::size_t own_first = 0, own_last = 0;
  while (!times[own_first].find(own_id)) ++own_first;
  own_last = times.size() - 1;
  while (!times[own_last].find(own_id)) --own_last;
  for (std::size_t i = own_first; i <= own_last; ++i) {
    if (!times[i].find(own_id)) {
      throw ScenarioError(file, times[i].rows.front().line, name_key,
                          "ownship '" + own_id + "' is missing at time " + num(times[i].t_s) +
                              " s; the ownship must be at every time from its first to its last");
    }
  }
  // One time is a seed of states (DAIDALUS's DAAGenerator projects them): flown on only for a stated duration.
  if (own_first == own_last && !options.duration_s) {
    throw ScenarioError(file, times[own_first].find(own_id)->line, time_key,
                        "only one time (" + num(times[own_first].t_s) + " s) for ownship '" + own_id +
                            "'; a recorded path needs at least two, or a duration (--duration-s) to fly the states on");
  }
  std::vector<std::string> intruder_ids;
  for (const std::string& a : aircraft)
    if (a != own_id) intruder_ids.push_back(a);
  if (intruder_ids.empty()) {
    throw ScenarioError(file, times.front().rows.front().line, name_key,
                        "only one aircraft ('" + own_id + "'): no intruder");
  }

  const Row& own_origin = *times[own_first].find(own_id);
  const double t0 = times[own_first].t_s;
  const Frame frame(layout, own_origin);

  // The wind: the ownship's ground velocity less its air velocity, or the parameter lines; one constant vector.
  std::optional<Vec3> wind = wind_line;
  if (layout.extra[kHeading]) {
    const Vec3 first = frame.wind(own_origin);
    for (std::size_t i = own_first; i <= own_last; ++i) {
      const Row& row = *times[i].find(own_id);
      const Vec3 w = frame.wind(row);
      if ((w - first).norm() > kWindAgreement_mps) {
        throw ScenarioError(file, row.line, layout.extra[kHeading]->label,
                            "the wind (ground velocity less air velocity) is " + num((w - first).norm()) +
                                " m/s away from the first record's; a .daa wind is flown as one constant vector");
      }
    }
    if (wind && (*wind - first).norm() > kWindAgreement_mps) {
      throw ScenarioError(file, own_origin.line, layout.extra[kHeading]->label,
                          "the wind of the heading and airspeed columns differs from the wind_norm line's by " +
                              num((*wind - first).norm()) + " m/s");
    }
    wind = first;
  }
  const Vec3 w = wind.value_or(Vec3::Zero());

  LoadedScenario out;
  out.path = path;
  sim::Scenario& s = out.scenario;
  s.name = scenarioName(path);
  const double span = times[own_last].t_s - t0;
  s.duration_s = options.duration_s.value_or(span);
  s.dt_s = options.dt_s;
  s.t_sam_s = options.t_sam_s;
  s.limits = options.limits;
  s.wind.velocity_mps = w;
  const Vec3 first_air = frame.state(own_origin, t0).velocity_mps - w;
  if (options.vertical_rate_mps) {
    const double angle = std::asin(std::min(1.0, *options.vertical_rate_mps / first_air.norm()));
    s.limits.climb_max_rad = s.limits.dive_max_rad = angle;
  }
  if (options.vertical_accel_mps2) s.limits.elevation_rate_max_rad_s = *options.vertical_accel_mps2 / first_air.norm();
  s.guidance = options.guidance;
  s.strategy_params = options.strategy_params;
  s.alerting = options.alerting;
  s.well_clear = options.well_clear;
  s.nmac = options.nmac;
  yaml::deriveGuidance(s.limits, s.t_sam_s, s.guidance);
  if (s.duration_s < s.t_sam_s) {
    throw ScenarioError(file, times[own_last].rows.front().line, time_key,
                        "the flight spans " + num(s.duration_s) + " s, less than one decision sample (t_sam_s = " +
                            num(s.t_sam_s) + " s)");
  }

  s.ownship.id = own_id;
  s.ownship.replay_recorded = options.replay_ownship;
  for (std::size_t i = own_first; i <= own_last; ++i) {
    const Row& row = *times[i].find(own_id);
    const TimedState state = frame.state(row, t0);
    checkOwnshipLimits(file, layout, row, state.velocity_mps - w, s.limits);
    s.ownship.recorded_plan.push_back(state);
  }
  s.ownship.position_m = s.ownship.recorded_plan.front().position_m;
  s.ownship.velocity_mps = s.ownship.recorded_plan.front().velocity_mps - w;

  // Intruders: their records through the air (the wind carries them again in flight), present over each run of
  // consecutive file times that lists them; always present (no intervals) when every time does.
  for (const std::string& id : intruder_ids) {
    sim::IntruderSpec b;
    b.id = id;
    bool listed_before = false;
    for (std::size_t i = 0; i < times.size(); ++i) {
      const Row* row = times[i].find(id);
      if (!row) {
        listed_before = false;
        continue;
      }
      TimedState state = frame.state(*row, t0);
      state.position_m -= w * state.t_s;
      state.velocity_mps -= w;
      b.motion.records.push_back(state);
      if (layout.hasSum()) {
        const auto& e = row->extra;
        b.record_uncertainty.push_back({.position_east_m = e[kSEw], .position_north_m = e[kSNs],
                                        .position_east_north_m = e[kSEn], .position_up_m = e[kSU],
                                        .velocity_east_mps = e[kVEw], .velocity_north_mps = e[kVNs],
                                        .velocity_east_north_mps = e[kVEn], .velocity_up_mps = e[kVU]});
      }
      if (!listed_before) b.present_s.push_back({state.t_s, state.t_s});
      b.present_s.back()[1] = i + 1 == times.size() ? kInfinity : state.t_s;
      listed_before = true;
    }
    if (b.present_s.size() == 1 && b.present_s.front()[0] == times.front().t_s - t0 &&
        b.present_s.front()[1] == kInfinity) {
      b.present_s.clear();
    }
    s.intruders.push_back(std::move(b));
  }

  std::string description = "DAIDALUS encounter " + path.filename().string() + ": ownship " + own_id +
                            ", intruders " + listOf(intruder_ids) + ", " + std::to_string(own_last - own_first + 1) +
                            " times from " + num(t0) + " s";
  if (!s.wind.calm()) description += ", wind " + num(w.norm()) + " m/s";
  if (s.duration_s > span) {
    out.recorded_until_s = span;
    description += "; flown to " + num(s.duration_s) + " s, the recorded traffic going on along its last state after " +
                   num(span) + " s";
  }
  out.description = description;
  out.warnings = options.warnings;
  if (!unmapped.empty()) out.warnings.push_back(unmappedWarning(file, unmapped));
  if (!layout.skipped.empty()) out.warnings.push_back(file + ": columns not used: " + listOf(layout.skipped));
  const std::size_t outside = std::count_if(rows.begin(), rows.end(), [&](const Row& r) {
    return r.t_s < times[own_first].t_s || r.t_s > times[own_last].t_s;
  });
  if (outside > 0) {
    out.warnings.push_back(file + ": " + std::to_string(outside) + " rows outside the ownship's times (" + num(t0) +
                           " to " + num(times[own_last].t_s) + " s) give the traffic's motion there but are not flown");
  }
  try {
    s.validate();
  } catch (const std::invalid_argument& ex) {
    throw ScenarioError(file, 0, "", ex.what());  // settings the file does not hold (t_sam, dt, limits)
  }
  return out;
}

}  // namespace deconflict::io

// DAIDALUS configuration parameters onto DaaOptions (daa_conf.hpp). Each key that maps is listed once below with
// the quantity it sets; everything else is returned to the caller, who warns about it in one line.
#include "daa_conf.hpp"

#include "detail.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace deconflict::io::daa {

using detail::num;

namespace {

struct Mapping {
  std::string_view key;
  // Sets what the key means in `o`; `p` is the parameter as read.
  std::function<void(const std::string& file, const Parameter& p, DaaOptions& o)> apply;
};

double positiveOrZero(const std::string& file, const Parameter& p, double x) {
  if (!(x >= 0.0)) throw ScenarioError(file, p.line, p.key, "must be >= 0, got " + num(x));
  return x;
}

int count(const std::string& file, const Parameter& p) {
  const double x = quantity(file, p, Kind::kUnitless, "[unitless]");
  if (!(x >= 0.0 && x <= 1000.0 && x == std::floor(x)))
    throw ScenarioError(file, p.line, p.key, "expected a whole number, got '" + p.value + "'");
  return static_cast<int>(x);
}

// DAIDALUS's SUM z-scores (horizontal and vertical, position and velocity) against es-robust's one scale on the
// tube's sigmas: the largest of those given, the conservative reading.
void raiseSigmaScale(DaaOptions& o, double z) {
  auto& params = o.strategy_params["es-robust"];
  const auto it = params.find("tube_sigma_scale");
  const double current = it != params.end() && std::holds_alternative<double>(it->second) ? std::get<double>(it->second) : 0.0;
  params["tube_sigma_scale"] = std::max(current, z);
}

const std::vector<Mapping>& mappings() {
  static const std::vector<Mapping> table = {
      // Kinematics of the ownship. DAIDALUS takes a turn rate of 0 to mean "from the bank angle", and a bank angle
      // of 0 "instantaneous turns": both leave our limit as it is.
      {"turn_rate",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         const double deg_s = positiveOrZero(f, p, quantity(f, p, Kind::kAngularRate, "[deg/s]"));
         if (deg_s > 0.0) o.limits.turn_rate_max_rad_s = degToRad(deg_s);
       }},
      {"bank_angle",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         const double deg = positiveOrZero(f, p, quantity(f, p, Kind::kAngle, "[deg]"));
         if (deg > 0.0) o.limits.bank_max_rad = degToRad(deg);
       }},
      {"horizontal_accel",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         o.limits.acceleration_max_mps2 = quantity(f, p, Kind::kAcceleration, "[m/s^2]");
       }},
      // Vertical rate and acceleration become the climb / dive angle and the elevation rate at the ownship's first
      // recorded speed (loadDaa), as our model limits angles, not rates.
      {"vertical_rate",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         o.vertical_rate_mps = positiveOrZero(f, p, quantity(f, p, Kind::kSpeed, "[fpm]"));
       }},
      {"vertical_accel",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         o.vertical_accel_mps2 = positiveOrZero(f, p, quantity(f, p, Kind::kAcceleration, "[G]"));
       }},
      {"min_hs",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         o.limits.speed_min_mps = quantity(f, p, Kind::kSpeed, "[knot]");
       }},
      {"max_hs",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         o.limits.speed_max_mps = quantity(f, p, Kind::kSpeed, "[knot]");
       }},
      // DAIDALUS's collision avoidance cylinder: our near mid-air collision (`well_clear: nmac:`).
      {"horizontal_nmac",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         o.nmac.dthr_m = quantity(f, p, Kind::kLength, "[ft]");
         if (!(o.nmac.dthr_m > 0.0)) throw ScenarioError(f, p.line, p.key, "must be > 0, got " + num(o.nmac.dthr_m));
       }},
      {"vertical_nmac",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         o.nmac.zthr_m = quantity(f, p, Kind::kLength, "[ft]");
         if (!(o.nmac.zthr_m > 0.0)) throw ScenarioError(f, p.line, p.key, "must be > 0, got " + num(o.nmac.zthr_m));
       }},
      // Alerting (core/alerting.hpp).
      {"lookahead_time",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         // The alert monitor's lookahead and ES's (avoidance.lookahead_s): nothing farther ahead is acted on.
         o.alerting.lookahead_s = quantity(f, p, Kind::kTime, "[s]");
         o.guidance.avoidance.lookahead_s = positiveOrZero(f, p, o.alerting.lookahead_s);
       }},
      {"hysteresis_time",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         o.alerting.hysteresis_s = positiveOrZero(f, p, quantity(f, p, Kind::kTime, "[s]"));
       }},
      {"persistence_time",
       [](const std::string& f, const Parameter& p, DaaOptions& o) {
         o.alerting.persistence_s = positiveOrZero(f, p, quantity(f, p, Kind::kTime, "[s]"));
       }},
      {"alerting_m", [](const std::string& f, const Parameter& p, DaaOptions& o) { o.alerting.m = count(f, p); }},
      {"alerting_n", [](const std::string& f, const Parameter& p, DaaOptions& o) { o.alerting.n = count(f, p); }},
      {"h_pos_z_score", [](const std::string& f, const Parameter& p, DaaOptions& o) {
         raiseSigmaScale(o, positiveOrZero(f, p, quantity(f, p, Kind::kUnitless, "[unitless]")));
       }},
      {"h_vel_z_score_max", [](const std::string& f, const Parameter& p, DaaOptions& o) {
         raiseSigmaScale(o, positiveOrZero(f, p, quantity(f, p, Kind::kUnitless, "[unitless]")));
       }},
      {"v_pos_z_score", [](const std::string& f, const Parameter& p, DaaOptions& o) {
         raiseSigmaScale(o, positiveOrZero(f, p, quantity(f, p, Kind::kUnitless, "[unitless]")));
       }},
      {"v_vel_z_score", [](const std::string& f, const Parameter& p, DaaOptions& o) {
         raiseSigmaScale(o, positiveOrZero(f, p, quantity(f, p, Kind::kUnitless, "[unitless]")));
       }},
  };
  return table;
}

// ---- The alerter: DAIDALUS's `alerters = A, B, ...` and A's levels and detectors. ----

// The first alerter is the one every intruder gets (DAIDALUS's default alerter index 1); its keys:
//   A_alert_K_alerting_time, A_alert_K_early_alerting_time, A_alert_K_detector = det_J,
//   A_det_J_WCV_DTHR / _WCV_ZTHR / _WCV_TTHR / _WCV_TCOA (WCV_TAUMOD, WCV_TAUMOD_SUM: our do365),
//   A_det_J_D / _H (CDCylinder: our cylinder), A_load_core_detection_det_J = the detector's class.
// A_alert_K_region and corrective_region choose the loss volume (applyAlerter). Keys of the other alerters, and
// A's spreads (bands), are not used.
struct LevelKeys {
  const Parameter* alerting_time = nullptr;
  const Parameter* early_alerting_time = nullptr;
  const Parameter* detector = nullptr;
};

// DAIDALUS's bands regions in their order of severity (BandsRegion::orderOfConflictRegion), as a level's region and
// corrective_region name them.
int regionOrder(const std::string& file, const Parameter& p) {
  static constexpr const char* kRegions[] = {"NONE", "FAR", "MID", "NEAR"};
  for (int k = 0; k < 4; ++k)
    if (p.value == kRegions[k]) return k;
  throw ScenarioError(file, p.line, p.key, "expected a region NONE, FAR, MID or NEAR, got '" + p.value + "'");
}

const Parameter* findKey(const std::vector<Parameter>& ps, const std::string& key) {
  const auto it = std::find_if(ps.begin(), ps.end(), [&](const Parameter& p) { return p.key == key; });
  return it == ps.end() ? nullptr : &*it;
}

// Reads the first alerter into o.alerting, and its corrective level's volume into o.well_clear (the loss of well
// clear: DAIDALUS's corrective level is the first whose region is corrective_region, NEAR by default
// (Alerter::alertLevelForRegion); without such a level, the most severe one), and marks the keys it used.
void applyAlerter(const std::string& file, const std::vector<Parameter>& ps, DaaOptions& o, std::vector<bool>& used) {
  const Parameter* alerters = findKey(ps, "alerters");
  if (!alerters) return;
  used[static_cast<std::size_t>(alerters - ps.data())] = true;
  const Parameter* corrective_key = findKey(ps, "corrective_region");
  if (corrective_key) used[static_cast<std::size_t>(corrective_key - ps.data())] = true;
  const int corrective = corrective_key ? regionOrder(file, *corrective_key) : 3;
  int corrective_level = 0;
  const std::vector<std::string_view> names = splitFields(alerters->value);
  if (names.empty()) throw ScenarioError(file, alerters->line, "alerters", "no alerter named");
  const std::string a(names.front());
  const auto take = [&](const std::string& key) -> const Parameter* {
    const Parameter* p = findKey(ps, key);
    if (p) used[static_cast<std::size_t>(p - ps.data())] = true;
    return p;
  };
  core::AlertingParams out = o.alerting;
  int count = 0;
  for (int k = 1; k <= core::kMaxAlertLevels + 1; ++k) {
    const std::string level = a + "_alert_" + std::to_string(k) + "_";
    LevelKeys keys{take(level + "alerting_time"), take(level + "early_alerting_time"), take(level + "detector")};
    if (!keys.alerting_time && !keys.early_alerting_time && !keys.detector) break;
    if (k > core::kMaxAlertLevels) {
      throw ScenarioError(file, (keys.alerting_time ? keys.alerting_time : keys.early_alerting_time ? keys.early_alerting_time : keys.detector)->line,
                          level + "alerting_time", "a fourth alert level; deconflict's alerting has three at most");
    }
    for (const auto& [p, name] : {std::pair{keys.alerting_time, "alerting_time"}, std::pair{keys.detector, "detector"}}) {
      if (!p) throw ScenarioError(file, alerters->line, level + name, "missing for alerter " + a + "'s level " + std::to_string(k));
    }
    if (const Parameter* region = take(level + "region"); region && corrective_level == 0 && regionOrder(file, *region) == corrective)
      corrective_level = k;
    core::AlertLevelSpec spec;
    spec.alerting_time_s = quantity(file, *keys.alerting_time, Kind::kTime, "[s]");
    spec.early_alerting_time_s =
        keys.early_alerting_time ? quantity(file, *keys.early_alerting_time, Kind::kTime, "[s]") : spec.alerting_time_s;
    const std::string det = a + "_" + keys.detector->value + "_";
    const Parameter* cls = take(a + "_load_core_detection_" + keys.detector->value);
    const std::string class_name = cls ? cls->value.substr(cls->value.rfind('.') + 1) : "WCV_TAUMOD";
    if (class_name == "WCV_TAUMOD" || class_name == "WCV_TAUMOD_SUM") {
      core::WellClearVolume w = core::WellClearVolume::do365();
      const auto length = [&](const char* t, double& into) {
        if (const Parameter* p = take(det + t)) into = quantity(file, *p, Kind::kLength, "[m]");
      };
      const auto time = [&](const char* t, double& into) {
        if (const Parameter* p = take(det + t)) into = quantity(file, *p, Kind::kTime, "[s]");
      };
      length("WCV_DTHR", w.dmod_m);
      w.hmd_m = w.dmod_m;  // DAIDALUS's WCV_TAUMOD has one threshold for both
      length("WCV_ZTHR", w.zthr_m);
      time("WCV_TTHR", w.tthr_s);
      time("WCV_TCOA", w.tcoa_s);
      spec.volume = w;
    } else if (class_name == "CDCylinder") {
      core::WellClearVolume w = core::WellClearVolume::cylinder(5.0 * kNauticalMile, 1000.0 * kFoot);  // DAIDALUS's CD3D
      if (const Parameter* p = take(det + "D")) w.dthr_m = quantity(file, *p, Kind::kLength, "[nmi]");
      if (const Parameter* p = take(det + "H")) w.zthr_m = quantity(file, *p, Kind::kLength, "[ft]");
      spec.volume = w;
    } else {
      throw ScenarioError(file, cls->line, cls->key,
                          "detector '" + cls->value + "' is not one deconflict has (WCV_TAUMOD, WCV_TAUMOD_SUM: do365; "
                          "CDCylinder: cylinder)");
    }
    out.levels[static_cast<std::size_t>(k - 1)] = spec;
    count = k;
  }
  if (count == 0) throw ScenarioError(file, alerters->line, "alerters", "alerter " + a + " has no alert levels");
  out.level_count = count;
  try {
    out.validate();
  } catch (const std::invalid_argument& ex) {
    throw ScenarioError(file, alerters->line, "alerters", ex.what());
  }
  o.alerting = out;
  o.well_clear = out.levels[static_cast<std::size_t>((corrective_level > 0 ? corrective_level : count) - 1)].volume;
}

}  // namespace

std::vector<Parameter> readParameters(const std::string& file, const std::vector<Line>& lines, bool only_parameters) {
  std::vector<Parameter> out;
  for (const Line& line : lines) {
    std::optional<Parameter> p = parameterOf(line);
    if (!p) {
      if (!only_parameters) break;
      throw ScenarioError(file, line.number, "line", "expected 'key = value [unit]', got '" + line.text + "'");
    }
    if (p->key.empty()) throw ScenarioError(file, line.number, "line", "no key before '='");
    for (const Parameter& q : out) {
      if (q.key == p->key)
        throw ScenarioError(file, line.number, p->key, "given twice (also line " + std::to_string(q.line) + ")");
    }
    out.push_back(std::move(*p));
  }
  return out;
}

std::vector<std::string> applyParameters(const std::string& file, const std::vector<Parameter>& parameters,
                                         DaaOptions& options) {
  DaaOptions out = options;
  std::vector<std::string> unmapped;
  const Parameter* last_limit = nullptr;
  std::vector<bool> used(parameters.size(), false);
  applyAlerter(file, parameters, out, used);
  for (const Parameter& p : parameters) {
    if (used[static_cast<std::size_t>(&p - parameters.data())]) continue;
    const auto& table = mappings();
    const auto m = std::find_if(table.begin(), table.end(), [&](const Mapping& x) { return x.key == p.key; });
    if (m == table.end()) {
      unmapped.push_back(p.key);
      continue;
    }
    m->apply(file, p, out);
    last_limit = &p;
  }
  try {
    out.limits.validate();
    out.alerting.validate();
  } catch (const std::invalid_argument& ex) {
    throw ScenarioError(file, last_limit ? last_limit->line : 0, last_limit ? last_limit->key : "limits", ex.what());
  }
  options = std::move(out);
  return unmapped;
}

std::string unmappedWarning(const std::string& file, const std::vector<std::string>& keys) {
  if (keys.empty()) return {};
  std::string list;
  for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
  return file + ": " + std::to_string(keys.size()) + " DAIDALUS key" + (keys.size() == 1 ? "" : "s") +
         " do" + (keys.size() == 1 ? "es" : "") + " not map onto deconflict's settings and " +
         (keys.size() == 1 ? "is" : "are") + " not used: " + list;
}

}  // namespace deconflict::io::daa

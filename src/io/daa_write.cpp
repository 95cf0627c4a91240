// A flown run written back as a DAIDALUS encounter file (.daa): io::writeDaa (include/deconflict/io/daa.hpp).
#include <deconflict/io/daa.hpp>

#include <deconflict/io/format.hpp>
#include <deconflict/io/trace_reader.hpp>

#include "detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace deconflict::io {

using detail::num;

namespace {

// An intruder absent at a time (a recorded aircraft that comes and goes) has a trace row with every field empty.
bool absentAt(const Track& track, std::size_t i) {
  return track.uav != 0 && std::isnan(track[Col::x][i]) && std::isnan(track[Col::y][i]) && std::isnan(track[Col::z][i]);
}

// "# ..." lines describing a volume of summary.json.
std::string describeVolume(const nlohmann::json& v) {
  std::string out = v.value("volume", std::string("?"));
  for (const char* key : {"radius_m", "dthr_m", "dmod_m", "hmd_m", "zthr_m", "tthr_s", "tcoa_s"})
    if (const auto it = v.find(key); it != v.end() && it->is_number()) out += std::string(" ") + key + " " + num(it->get<double>());
  if (const auto it = v.find("alerting_time_s"); it != v.end() && it->is_number())
    out += ", alerting " + num(it->get<double>()) + " s, early " + num(v.value("early_alerting_time_s", 0.0)) + " s";
  return out;
}

std::string volumeComments(const nlohmann::json& summary) {
  std::string text;
  if (const auto w = summary.find("well_clear"); w != summary.end() && w->is_object())
    text += "# well clear (loss of separation): " + describeVolume(*w) + "\n";
  if (const auto a = summary.find("alerting"); a != summary.end() && a->is_object()) {
    int k = 0;
    for (const auto& level : a->value("levels", nlohmann::json::array()))
      text += "# alert level " + std::to_string(++k) + ": " + describeVolume(level) + "\n";
    const auto lookahead = a->find("lookahead_s");
    text += "# alerting lookahead " +
            (lookahead != a->end() && lookahead->is_number() ? num(lookahead->get<double>()) + " s" : std::string("unlimited")) +
            ", hysteresis " + num(a->value("hysteresis_s", 0.0)) + " s, persistence " + num(a->value("persistence_s", 0.0)) +
            " s, " + std::to_string(a->value("alerting_m", 0)) + " of " + std::to_string(a->value("alerting_n", 0)) + "\n";
  }
  return text;
}

double numberAt(const nlohmann::json& j, const std::string& key, const std::string& file, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) throw std::runtime_error(file + ": " + where + key + ": expected a number");
  return it->get<double>();
}

}  // namespace

std::filesystem::path writeDaa(const std::filesystem::path& run_dir, const std::filesystem::path& out_file) {
  const Run run = readRun(run_dir);
  const std::string summary = (run_dir / "summary.json").string();
  const std::string trace = (run_dir / "trace.csv").string();
  const auto t_sam_it = run.summary.find("t_sam_s");
  if (t_sam_it == run.summary.end() || !t_sam_it->is_number() || !(t_sam_it->get<double>() > 0.0))
    throw std::runtime_error(summary + ": t_sam_s: expected a number > 0");
  const double t_sam = t_sam_it->get<double>();

  const std::vector<Track>& tracks = run.trace.tracks;
  for (const Track& track : tracks) {
    if (track.size() != tracks.front().size() || track[Col::t] != tracks.front()[Col::t]) {
      throw std::runtime_error(trace + ": uav " + std::to_string(track.uav) + " (" + track.id +
                               ") is not sampled at the ownship's times");
    }
    for (std::size_t i = 0; i < track.size(); ++i) {
      if (absentAt(track, i)) continue;  // traffic that comes and goes: no row at that time
      for (const Col c : {Col::vx, Col::vy, Col::vz}) {
        if (!std::isfinite(track[c][i]))
          throw std::runtime_error(trace + ": " + std::string(kColumnNames[static_cast<std::size_t>(c)]) +
                                   ": missing or empty for uav " + std::to_string(track.uav));
      }
    }
  }

  std::string text;
  text += "# deconflict export-daa of " + run_dir.string() + ": scenario " +
          run.summary.value("scenario", std::string("?")) + ", strategy " +
          run.summary.value("strategy", std::string("?")) + "\n";
  text += "# Euclidean local frame of the run: sx east, sy north, sz up; one row per UAV every t_sam = " + num(t_sam) +
          " s, ownship first\n";
  text += volumeComments(run.summary);
  text += "NAME sx sy sz vx vy vz time\n";
  text += "[none] [m] [m] [m] [m/s] [m/s] [m/s] [s]\n";
  const std::vector<double>& t = tracks.front()[Col::t];
  char buf[256];
  for (std::size_t i = 0; i < t.size(); ++i) {
    // The trace holds every dt; the decision samples are its times on the t_sam grid (to the trace's 1e-4 s).
    const double samples = t[i] / t_sam;
    if (std::abs(samples - std::round(samples)) * t_sam > 5e-5) continue;
    for (const Track& track : tracks) {
      if (absentAt(track, i)) continue;
      const int n = std::snprintf(buf, sizeof buf, "%s, %.3f, %.3f, %.3f, %.4f, %.4f, %.4f, %.4f\n", track.id.c_str(),
                                  track[Col::x][i], track[Col::y][i], track[Col::z][i], track[Col::vx][i],
                                  track[Col::vy][i], track[Col::vz][i], t[i]);
      if (n < 0 || n >= static_cast<int>(sizeof buf)) throw std::runtime_error(trace + ": id too long: " + track.id);
      text += buf;
    }
  }
  // The default name is the scenario's, which summary.json holds (a run directory may be named anything).
  const std::filesystem::path target =
      out_file.empty() ? run_dir / (run.summary.value("scenario", std::string("run")) + ".daa") : out_file;
  if (target.has_parent_path()) createDirectories(target.parent_path());  // as run --out creates its directory
  writeText(target, text);
  return target;
}

std::filesystem::path writeDaaConf(const std::filesystem::path& run_dir, const std::filesystem::path& conf_file) {
  const std::string file = (run_dir / "summary.json").string();
  const nlohmann::json summary = readJson(run_dir / "summary.json");
  const auto a = summary.find("alerting");
  if (a == summary.end() || !a->is_object()) throw std::runtime_error(file + ": alerting: missing (a run older than the alert monitor)");
  std::string text = "# deconflict export-daa --conf of " + run_dir.string() + ": scenario " +
                     summary.value("scenario", std::string("?")) + ", strategy " + summary.value("strategy", std::string("?")) +
                     "\n# the alerting the run was monitored with and the ownship's limits, in DAIDALUS's syntax\n";
  const auto line = [&text](const std::string& key, double value, const char* unit) {
    text += key + " = " + num(value) + (unit[0] ? std::string(" [") + unit + "]" : std::string()) + "\n";
  };
  const auto lookahead = a->find("lookahead_s");
  if (lookahead != a->end() && lookahead->is_number()) line("lookahead_time", lookahead->get<double>(), "s");
  line("hysteresis_time", numberAt(*a, "hysteresis_s", file, "alerting."), "s");
  line("persistence_time", numberAt(*a, "persistence_s", file, "alerting."), "s");
  line("alerting_m", numberAt(*a, "alerting_m", file, "alerting."), "");
  line("alerting_n", numberAt(*a, "alerting_n", file, "alerting."), "");
  if (const auto l = summary.find("limits"); l != summary.end() && l->is_object()) {
    line("turn_rate", numberAt(*l, "turn_rate_max_deg_s", file, "limits."), "deg/s");
    line("bank_angle", numberAt(*l, "bank_max_deg", file, "limits."), "deg");
    line("horizontal_accel", numberAt(*l, "acceleration_max_mps2", file, "limits."), "m/s^2");
    line("min_hs", numberAt(*l, "speed_min_mps", file, "limits."), "m/s");
    line("max_hs", numberAt(*l, "speed_max_mps", file, "limits."), "m/s");
  }
  static constexpr const char* kRegions[] = {"NONE", "MID", "NEAR"};  // DAIDALUS's regions of DO-365's three levels
  const nlohmann::json levels = a->value("levels", nlohmann::json::array());
  // DAIDALUS's well clear is its corrective level's volume (the first level of region corrective_region), which is
  // how --settings reads a .conf's loss volume back: the first level whose volume is the run's well clear.
  if (const auto w = summary.find("well_clear"); w != summary.end() && w->is_object()) {
    std::size_t match = levels.size();
    for (std::size_t k = 0; k < levels.size() && match == levels.size(); ++k) {
      bool same = levels[k].is_object();
      for (const auto& [key, value] : levels[k].items())
        same = same && (key == "alerting_time_s" || key == "early_alerting_time_s" || (w->contains(key) && (*w)[key] == value));
      if (same) match = k;
    }
    if (match < levels.size()) {
      text += std::string("corrective_region = ") + kRegions[std::min<std::size_t>(match, 2)] + "\n";
    } else {
      text += "# the run's well clear (" + describeVolume(*w) + ") is no level's volume: DAIDALUS takes the corrective level's\n";
    }
  }
  text += "alerters = deconflict\n";
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const nlohmann::json& l = levels[k];
    const std::string where = "alerting.levels[" + std::to_string(k) + "].";
    const std::string level = "deconflict_alert_" + std::to_string(k + 1) + "_";
    const std::string det = "det_" + std::to_string(k + 1);
    text += level + "region = " + kRegions[std::min<std::size_t>(k, 2)] + "\n";
    line(level + "alerting_time", numberAt(l, "alerting_time_s", file, where), "s");
    line(level + "early_alerting_time", numberAt(l, "early_alerting_time_s", file, where), "s");
    text += level + "detector = " + det + "\n";
    const std::string volume = l.value("volume", std::string());
    const std::string prefix = "deconflict_" + det + "_";
    if (volume == "do365") {
      const double dmod = numberAt(l, "dmod_m", file, where), hmd = numberAt(l, "hmd_m", file, where);
      if (hmd != dmod) text += "# HMD " + num(hmd) + " m differs from DMOD; DAIDALUS's WCV_TAUMOD takes DTHR for both\n";
      line(prefix + "WCV_DTHR", dmod, "m");
      line(prefix + "WCV_ZTHR", numberAt(l, "zthr_m", file, where), "m");
      line(prefix + "WCV_TTHR", numberAt(l, "tthr_s", file, where), "s");
      line(prefix + "WCV_TCOA", numberAt(l, "tcoa_s", file, where), "s");
      text += "deconflict_load_core_detection_" + det + " = gov.nasa.larcfm.ACCoRD.WCV_TAUMOD\n";
    } else if (volume == "cylinder") {
      line(prefix + "D", numberAt(l, "dthr_m", file, where), "m");
      line(prefix + "H", numberAt(l, "zthr_m", file, where), "m");
      text += "deconflict_load_core_detection_" + det + " = gov.nasa.larcfm.ACCoRD.CDCylinder\n";
    } else {
      throw std::runtime_error(file + ": " + where + "volume: '" + volume + "' has no DAIDALUS detector (do365, cylinder)");
    }
  }
  if (conf_file.has_parent_path()) createDirectories(conf_file.parent_path());
  writeText(conf_file, text);
  return conf_file;
}

}  // namespace deconflict::io

// summary.json and the run directory (trace.csv + summary.json) of one scenario.
#include <deconflict/io/summary.hpp>

#include <deconflict/eval/sweep.hpp>
#include <deconflict/eval/track_log.hpp>
#include <deconflict/io/bands_csv.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/io/trace_csv.hpp>
#include <deconflict/io/world.hpp>
#include <deconflict/strategies/registry.hpp>

#include <cmath>
#include <string>
#include <variant>

namespace deconflict::io {

namespace {
using ojson = nlohmann::ordered_json;

ojson number(double x) { return roundedJson(x); }
/// Null for the -1 sentinels of sim::Episode (a time that never happened).
ojson optionalTime(double x) { return x < 0.0 ? ojson(nullptr) : number(x); }
ojson degrees(double rad) { return number(radToDeg(rad)); }
/// The time of a closest approach; null with no intruder (d_min infinite, itself written null): no approach, no time.
ojson closestTime(double d_min_m, double t_s) { return std::isfinite(d_min_m) ? number(t_s) : ojson(nullptr); }
// A scenario's override as its file gave it: a number (rounded as every double) or a flag.
ojson overrideJson(const sim::ParameterValue& v) {
  if (const bool* flag = std::get_if<bool>(&v)) return *flag;
  return parameterJson(v);
}

ojson episodeJson(const sim::Episode& e, double r_safe_m) {
  ojson j;
  j["start_s"] = number(e.start_s);
  j["recovery_start_s"] = optionalTime(e.recovery_start_s);
  j["end_s"] = optionalTime(e.end_s);
  j["avoidance_duration_s"] = optionalTime(e.avoidanceDuration());
  j["recovery_duration_s"] = optionalTime(e.recoveryDuration());
  j["d_min_m"] = number(e.d_min_m);
  j["d_min_minus_r_safe_m"] = number(e.d_min_m - r_safe_m);
  j["t_d_min_s"] = number(e.t_d_min_s);
  ojson modes;
  static constexpr core::Mode kModes[] = {core::Mode::kNone, core::Mode::kHorizontal, core::Mode::kVertical,
                                          core::Mode::kCombined};
  for (std::size_t i = 0; i < 4; ++i) modes[std::string(core::toString(kModes[i]))] = e.mode_counts[i];
  j["modes"] = modes;
  j["infeasible_samples"] = e.infeasible_samples;
  j["inside_samples"] = e.inside_samples;
  return j;
}

ojson paramsJson(const core::GuidanceParams& g) {
  ojson j;
  j["r_safe_m"] = number(g.avoidance.r_safe_m);
  j["c_r"] = number(g.avoidance.c_r);
  j["mode"] = std::string(core::toString(g.avoidance.mode));
  j["climb_max_deg"] = degrees(g.avoidance.climb_max_rad);
  j["dive_max_deg"] = degrees(g.avoidance.dive_max_rad);
  j["protect_approaching"] = g.avoidance.protect_approaching;
  j["tangency_tolerance_m"] = number(g.avoidance.tangency_tolerance_m);
  // Only when bounded, so that the paper's runs (unlimited) keep their bytes.
  if (g.avoidance.lookahead_s > 0.0) j["lookahead_s"] = number(g.avoidance.lookahead_s);
  j["after_avoidance"] = std::string(core::toString(g.after_avoidance));
  j["t_sam_s"] = number(g.t_sam_s);
  j["turn_rate_max_deg_s"] = degrees(g.turn_rate_max_rad_s);
  j["align_heading_tol_deg"] = degrees(g.align_heading_tol_rad);
  j["align_elevation_tol_deg"] = degrees(g.align_elevation_tol_rad);
  j["recovery_horizon_s"] = number(g.recovery_horizon_s);
  j["track_lookahead_s"] = number(g.track_lookahead_s);
  return j;
}

}  // namespace

nlohmann::ordered_json summaryJson(const LoadedScenario& loaded, const eval::ScenarioRun& flown) {
  const sim::Scenario& s = loaded.scenario;
  const sim::RunResult& run = flown.run;
  const sim::RunResult& no_avoidance = flown.no_avoidance;
  const sim::RunMetrics& m = run.metrics;
  const double r_safe = s.guidance.avoidance.r_safe_m;
  ojson j;
  j["scenario"] = s.name;
  j["description"] = loaded.description;
  j["strategy"] = flown.strategy;
  j["strategy_provenance"] = std::string(strategies::toString(flown.provenance));
  j["seed"] = s.seed;
  j["r_safe_m"] = number(r_safe);
  j["c_r"] = number(s.guidance.avoidance.c_r);
  j["alert_threshold_m"] = number(s.guidance.avoidance.alertThreshold());
  j["d_min_m"] = number(m.d_min_m);
  j["d_min_minus_r_safe_m"] = number(m.d_min_m - r_safe);
  j["t_d_min_s"] = closestTime(m.d_min_m, m.t_d_min_s);
  j["d_min_intruder"] = m.d_min_intruder >= 0 && static_cast<std::size_t>(m.d_min_intruder) < s.intruders.size()
                            ? ojson(s.intruders[static_cast<std::size_t>(m.d_min_intruder)].id)
                            : ojson(nullptr);
  j["loss_of_separation"] = m.loss_of_separation;
  // The alert monitor (sim::AlertObserver): the first time at or above each level, null if never reached.
  ojson first_level = ojson::object();
  for (std::size_t k = 0; k < m.first_alert_level_s.size(); ++k) {
    const double t = m.first_alert_level_s[k];
    first_level[std::to_string(k + 1)] = t >= 0.0 ? number(t) : ojson(nullptr);
  }
  j["first_alert_level_s"] = first_level;
  // The volume a loss of separation is counted against, and the alert monitor's levels. With a cylinder or do365,
  // the least normalised range against it (sim::VolumeObserver; < 1: inside) and the NMAC cylinder's.
  ojson well_clear = wellClearJson(s.separationVolume());
  if (s.separationVolume().kind != core::VolumeKind::kSphere) {
    well_clear["ratio_min"] = std::isfinite(m.well_clear_ratio) ? number(m.well_clear_ratio) : ojson(nullptr);
    well_clear["t_ratio_min_s"] = closestTime(m.well_clear_ratio, m.t_well_clear_ratio_s);
    well_clear["no_avoidance_ratio_min"] =
        std::isfinite(no_avoidance.metrics.well_clear_ratio) ? number(no_avoidance.metrics.well_clear_ratio) : ojson(nullptr);
    ojson nmac = wellClearJson(s.nmac);
    nmac["ratio_min"] = std::isfinite(m.nmac_ratio) ? number(m.nmac_ratio) : ojson(nullptr);
    nmac["nmac"] = m.nmac;
    well_clear["nmac"] = nmac;
  }
  j["well_clear"] = well_clear;
  j["alerting"] = alertingJson(s.alerting);
  ojson episodes = ojson::array();
  for (const sim::Episode& e : m.episodes) episodes.push_back(episodeJson(e, r_safe));
  j["episodes"] = episodes;
  j["bank_cmd_requested_max_deg"] = degrees(m.bank_requested_max_rad);
  j["bank_cmd_applied_max_deg"] = degrees(m.bank_applied_max_rad);
  j["elevation_cmd_requested_max_deg"] = degrees(m.elevation_requested_max_rad);
  j["elevation_cmd_applied_max_deg"] = degrees(m.elevation_applied_max_rad);
  j["turn_rate_requested_max_deg_s"] = degrees(m.turn_rate_requested_max_rad_s);
  j["turn_rate_applied_max_deg_s"] = degrees(m.turn_rate_applied_max_rad_s);
  j["turn_rate_flown_max_deg_s"] = degrees(m.turn_rate_flown_max_rad_s);
  j["speed_min_mps"] = number(m.speed_min_mps);
  j["speed_max_mps"] = number(m.speed_max_mps);
  j["max_path_deviation_m"] = number(m.cost.max_path_deviation_m);
  j["max_plan_offset_m"] = number(m.cost.max_plan_offset_m);
  j["commands_within_limits"] = m.commands_within_limits;
  j["decisions"] = m.decisions;
  j["no_avoidance_d_min_m"] = number(no_avoidance.metrics.d_min_m);
  j["no_avoidance_d_min_minus_r_safe_m"] = number(no_avoidance.metrics.d_min_m - r_safe);
  j["no_avoidance_t_d_min_s"] = closestTime(no_avoidance.metrics.d_min_m, no_avoidance.metrics.t_d_min_s);
  j["limits"] = limitsJson(s.limits);
  // Only when they are not the defaults, so that a run in the still, perfectly seen world keeps its bytes.
  if (!s.sensing.perfect()) j["sensing"] = sensingJson(s.sensing);
  if (!s.wind.calm()) j["wind"] = windJson(s.wind);
  j["params"] = paramsJson(s.guidance);
  ojson sp = ojson::object();
  for (const auto& [name, params] : s.strategy_params) {
    ojson p = ojson::object();
    for (const auto& [key, value] : params) p[key] = overrideJson(value);
    sp[name] = p;
  }
  j["strategy_params"] = sp;
  j["ownship"] = s.ownship.id;
  ojson ids = ojson::array();
  for (const auto& i : s.intruders) ids.push_back(i.id);
  j["intruders"] = ids;
  j["duration_s"] = number(s.duration_s);
  j["dt_s"] = number(s.dt_s);
  j["t_sam_s"] = number(s.t_sam_s);
  j["integration"] = run.integration;
  // Only for a recording flown past its end, and for files with something not used: other runs keep their bytes.
  if (loaded.recorded_until_s >= 0.0) j["recorded_until_s"] = number(loaded.recorded_until_s);
  if (!loaded.warnings.empty()) j["warnings"] = loaded.warnings;
  // The flight's numbers as a sweep line gives them (same fields, same rounding): `run --integration sweep` on a
  // replayed encounter reproduces its sweep line here.
  ojson flight;
  appendOutcomeJson(flight, eval::outcomeOf(m), s, std::nullopt);
  ojson per_intruder = ojson::object();
  for (std::size_t i = 0; i < s.intruders.size(); ++i) per_intruder[s.intruders[i].id] = number(m.intruder_d_min_m[i]);
  flight["intruder_d_min_m"] = per_intruder;
  j["flight"] = flight;
  // The parameters the strategy ran with (defaults and derived values resolved), beside the scenario's overrides.
  j["strategy_parameters"] = parametersJson(flown.parameters);
  return j;
}

nlohmann::ordered_json tracksJson(const sim::Scenario& scenario, const std::vector<eval::IntruderTrackLog>& logs) {
  ojson intruders = ojson::array();
  for (const eval::IntruderTrackLog& log : logs) {
    const auto column = [](const auto& values, double scale = 1.0) {
      ojson c = ojson::array();
      for (const auto v : values) c.push_back(number(scale * static_cast<double>(v)));
      return c;
    };
    ojson j;
    j["id"] = scenario.intruders[static_cast<std::size_t>(log.intruder)].id;
    j["t_cpa_s"] = number(log.t_cpa_s);
    j["t_s"] = column(log.t_s);
    j["reports"] = log.reports;
    j["weight_cv"] = column(log.weight_cv);
    j["weight_ct"] = column(log.weight_ct);
    j["weight_ca"] = column(log.weight_ca);
    j["turn_rate_est_deg_s"] = column(log.turn_rate_est_rad_s, radToDeg(1.0));
    j["turn_rate_true_deg_s"] = column(log.turn_rate_true_rad_s, radToDeg(1.0));
    j["acceleration_est_mps2"] = column(log.acceleration_est_mps2);
    j["acceleration_true_mps2"] = column(log.acceleration_true_mps2);
    j["lookahead_s"] = column(log.lookahead_s);
    j["cpa_error_m"] = column(log.cpa_error_m);
    j["cpa_tube_radius_m"] = column(log.cpa_tube_radius_m);
    j["cpa_inside"] = log.cpa_inside;
    intruders.push_back(std::move(j));
  }
  ojson out;
  out["strategy"] = "es-robust";
  out["intruders"] = std::move(intruders);
  return out;
}
namespace {
/// The trace to the file and to the caller's sink.
class TeeSink final : public sim::TraceSink {
 public:
  TeeSink(sim::TraceSink& first, sim::TraceSink* second) : first_(first), second_(second) {}
  void write(const sim::TraceRow& row) override {
    first_.write(row);
    if (second_) second_->write(row);
  }
  // Without this, every reports.csv stayed a header: the default drops reports.
  void writeReport(const sim::ReportRow& row) override {
    first_.writeReport(row);
    if (second_) second_->writeReport(row);
  }

 private:
  sim::TraceSink& first_;
  sim::TraceSink* second_;
};
}  // namespace

RunOutputs runScenario(const LoadedScenario& loaded, const std::string& strategy,
                       const std::filesystem::path& out_dir, std::optional<sim::IntegrationPolicy> integration,
                       bool write_bands) {
  loaded.scenario.validate();
  // Built before anything is written, so a bad name leaves no directory behind.
  auto flown = strategies::makeStrategy(strategy, loaded.scenario);
  return runScenario(loaded, *flown, out_dir, integration, nullptr, write_bands);
}

RunOutputs runScenario(const LoadedScenario& loaded, strategies::Strategy& strategy,
                       const std::filesystem::path& out_dir, std::optional<sim::IntegrationPolicy> integration,
                       sim::TraceSink* also, bool write_bands) {
  const sim::Scenario& s = loaded.scenario;
  s.validate();
  // Checked before anything is written.
  const std::optional<core::BandsParams> bands_params =
      write_bands ? std::optional(sim::bandsParamsFor(s.alerting, s.limits, s.ownship.velocity_mps.norm())) : std::nullopt;
  const sim::IntegrationPolicy policy = integration.value_or(s.fixedStepPolicy());
  createDirectories(out_dir);
  RunOutputs out;
  eval::TrackLogObserver track_log(s.intruders.size());
  {
    // What the strategy saw, beside the truth, when it did not see the truth; never a stale file of another run.
    const std::filesystem::path reports = out_dir / "reports.csv";
    if (s.sensing.perfect()) std::filesystem::remove(reports);
    CsvTraceSink file(out_dir / "trace.csv", uavIds(s), s.sensing.perfect() ? std::filesystem::path() : reports);
    TeeSink sink(file, also);
    const std::filesystem::path bands_path = out_dir / "bands.csv";
    std::optional<CsvBandsSink> bands_file;
    std::optional<sim::BandsObserver> bands;
    if (bands_params) {
      bands.emplace(*bands_params, s.intruders.size(), bands_file.emplace(bands_path));
    } else {
      std::filesystem::remove(bands_path);  // never a stale file of another run
    }
    sim::Observer* extra[] = {&track_log, bands ? static_cast<sim::Observer*>(&*bands) : nullptr};
    out.flown = eval::flyScenario(s, strategy, &sink, policy, std::span(extra, bands ? 2 : 1));
    file.close();
    if (bands_file) bands_file->close();
  }
  out.summary = summaryJson(loaded, out.flown);
  writeText(out_dir / "summary.json", dumpJson(out.summary));
  const std::vector<eval::IntruderTrackLog> logs = track_log.finish(out.flown.run.metrics.intruder_t_d_min_s);
  if (logs.empty()) {
    std::filesystem::remove(out_dir / "tracks.json");  // never a stale file of another run
  } else {
    writeText(out_dir / "tracks.json", dumpJson(tracksJson(s, logs)));
  }
  return out;
}

}  // namespace deconflict::io

// The sweep's records, JSON lines and summary. Everything here is a pure function of the records in (index,
// strategy) order, so the bytes do not depend on how the encounters were split across threads or ranks.
#include <deconflict/io/sweep.hpp>

#include <deconflict/eval/statistics.hpp>
#include <deconflict/eval/sweep_summary.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/strategy_params.hpp>
#include <deconflict/io/world.hpp>
#include <deconflict/strategies/registry.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>

namespace deconflict::io {

namespace {

using encounters::MotionType;
using eval::SweepRecord;
using nlohmann::ordered_json;

// round6 (io.hpp) as JSON, null when not finite.
ordered_json r6(double x) { return std::isfinite(x) ? ordered_json(round6(x)) : ordered_json(nullptr); }

ordered_json rateJson(const eval::Rate& r) {
  return {{"count", r.count},
          {"rate", r.rate ? r6(*r.rate) : ordered_json(nullptr)},
          {"wilson95", ordered_json::array({r6(r.wilson95.lo), r6(r.wilson95.hi)})}};
}

ordered_json percentilesJson(const eval::Percentiles& p) {
  ordered_json j = ordered_json::object();
  if (p.empty) return j;
  j["min"] = r6(p.min);
  for (std::size_t i = 0; i < eval::kSummaryPercentiles.size(); ++i) {
    char key[8];
    std::snprintf(key, sizeof key, "p%02d", static_cast<int>(std::lround(eval::kSummaryPercentiles[i] * 100)));
    j[key] = r6(p.at[i]);
  }
  j["max"] = r6(p.max);
  return j;
}

ordered_json optionalJson(const std::optional<double>& x) { return x ? r6(*x) : ordered_json(nullptr); }

std::string ratioKey(core::VolumeKind volume) { return depthFigureKey(volume); }

ordered_json groupJson(const eval::GroupStats& g, core::VolumeKind volume) {
  ordered_json j;
  j["encounters"] = g.encounters;
  j["loss_of_separation"] = rateJson(g.loss_of_separation);
  j["near_collision"] = rateJson(g.near_collision);
  j[ratioKey(volume) + "_p50"] = optionalJson(g.d_min_over_r_safe_p50);
  return j;
}

ordered_json costJson(const eval::CostStats& c) {
  return {{"mean", r6(c.mean)}, {"p95", optionalJson(c.p95)}, {"max", optionalJson(c.max)}};
}

ordered_json intervalJson(const std::optional<eval::Interval>& i) {
  return i ? ordered_json::array({r6(i->lo), r6(i->hi)}) : ordered_json(nullptr);
}

}  // namespace

void appendVersusNoneJson(ordered_json& j, const std::optional<eval::VersusNone>& versus_none) {
  if (!versus_none) {
    for (const char* key : {"induced_loss_of_separation", "resolved_loss_of_separation", "risk_ratio", "closer_than_none"})
      j[key] = nullptr;
    return;
  }
  const eval::VersusNone& v = *versus_none;
  j["induced_loss_of_separation"] = rateJson(v.induced);
  j["resolved_loss_of_separation"] = rateJson(v.resolved);
  j["risk_ratio"] = {{"value", optionalJson(v.risk_ratio.value)},
                     {"ci95", intervalJson(v.risk_ratio.ci95)},
                     {"lost_by_both", v.both_lost}};
  j["closer_than_none"] = rateJson(v.closer);
}

std::string depthFigureKey(core::VolumeKind volume) {
  return volume == core::VolumeKind::kSphere ? "d_min_over_r_safe" : "well_clear_ratio";
}

void appendVolumeDefinitions(ordered_json& j, const encounters::EncounterModel& model) {
  const core::VolumeKind volume = model.well_clear.kind;
  if (volume == core::VolumeKind::kSphere) {
    j["r_collision"] = "d_min < r_collision_fraction * r_safe";
    return;
  }
  j["r_collision"] = "inside the NMAC cylinder: horizontal distance < " + deconflict::detail::shortest(model.nmac.dthr_m) +
                     " m and vertical < " + deconflict::detail::shortest(model.nmac.zthr_m) + " m";
  j["loss_of_separation_definition"] =
      "well-clear ratio < 1: inside the " + std::string(core::toString(volume)) +
      " volume (model.well_clear) at some time; the ratio is max(horizontal, vertical) range over its threshold";
}

std::string integrationNote(const model::FixedWingLimits& limits) {
  if (limits.t_phi_s == 0.0 && limits.t_theta_s == 0.0)
    return "RK4, 2 steps per t_sam (ideal response), closest approach in continuous time";
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "RK4, steps of at most half the shortest time constant (lagged response: T_phi %g s, T_theta %g s), "
                "closest approach in continuous time",
                limits.t_phi_s, limits.t_theta_s);
  return buf;
}

std::string worldNote(const nlohmann::ordered_json& summary) {
  std::string out;
  const auto& s = summary.value("sensing", ordered_json());
  const auto& w = summary.value("wind", ordered_json());
  if (s.is_object() && s.value("preset", std::string("perfect")) != "perfect")
    out += "Sensing " + s["preset"].get<std::string>() +
           (s.value("source", std::string()) == "--sensing" ? " (--sensing)" : "") + ". ";
  if (w.is_object() && (w.value("speed_mps", 0.0) != 0.0 || w.value("gust_sigma_h_mps", 0.0) != 0.0 ||
                        w.value("gust_sigma_v_mps", 0.0) != 0.0)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "Wind %.1f m/s, gusts %.2g / %.2g m/s (h / v), tau %.3g s. ",
                  w["speed_mps"].get<double>(), w["gust_sigma_h_mps"].get<double>(),
                  w["gust_sigma_v_mps"].get<double>(), w["gust_correlation_s"].get<double>());
    out += buf;
  }
  return out;
}

void appendOutcomeJson(ordered_json& j, const eval::Outcome& o, const sim::Scenario& s,
                       std::optional<bool> near_collision) {
  j["d_min_m"] = r6(o.d_min_m);
  j["t_d_min_s"] = std::isfinite(o.d_min_m) ? r6(o.t_d_min_s) : ordered_json(nullptr);  // no intruder: no closest time
  j["d_min_intruder"] = o.d_min_intruder >= 0 ? ordered_json(s.intruders[static_cast<std::size_t>(o.d_min_intruder)].id)
                                              : ordered_json(nullptr);
  j["loss_of_separation"] = o.loss_of_separation;
  if (near_collision) j["near_collision"] = *near_collision;
  if (o.volume != core::VolumeKind::kSphere) {  // absent with the sphere: every existing line keeps its bytes
    j["well_clear_ratio"] = std::isfinite(o.well_clear_ratio) ? r6(o.well_clear_ratio) : ordered_json(nullptr);
    j["nmac"] = o.nmac;
  }
  j["phase_at_d_min"] = std::string(core::toString(o.phase_at_d_min));
  j["first_alert_s"] = o.cost.first_alert_s >= 0.0 ? r6(o.cost.first_alert_s) : ordered_json(nullptr);
  j["modes"] = {{"horizontal", o.cost.mode_counts[1]}, {"vertical", o.cost.mode_counts[2]}, {"combined", o.cost.mode_counts[3]}};
  j["infeasible_samples"] = o.cost.infeasible_samples;
  j["inside_samples"] = o.cost.inside_samples;
  j["path_deviation_m"] = r6(o.cost.max_path_deviation_m);
  j["plan_offset_m"] = r6(o.cost.max_plan_offset_m);
  j["time_off_plan_s"] = r6(o.cost.time_off_plan_s);
  j["extra_distance_m"] = r6(o.cost.extra_distance_m);
  j["turn_effort_deg"] = r6(o.cost.turn_effort_deg);
  j["elevation_effort_deg_s"] = r6(o.cost.elevation_effort_deg_s);
}

ordered_json encounterJson(const encounters::Encounter& e, const std::string& strategy, const SweepRecord& rec,
                           double r_collision_fraction) {
  const sim::Scenario& s = e.scenario;
  const eval::Outcome& o = rec.outcome;
  ordered_json j;
  j["index"] = e.index;
  j["strategy"] = strategy;
  j["r_safe_m"] = r6(s.guidance.avoidance.r_safe_m);
  j["c_r"] = r6(s.guidance.avoidance.c_r);
  j["own_speed_mps"] = r6(s.ownship.velocity_mps.norm());
  j["own_turn_rate_deg_s"] = r6(radToDeg(s.ownship.heading_rate_rad_s));
  j["own_climb_deg"] = r6(radToDeg(elevationOf(s.ownship.velocity_mps)));
  ordered_json intruders = ordered_json::array();
  for (std::size_t i = 0; i < e.draws.size(); ++i) {
    const encounters::IntruderDraw& d = e.draws[i];
    ordered_json b;
    b["motion"] = std::string(encounters::toString(d.motion));
    b["t_ca_s"] = r6(d.t_ca_s);
    b["horizontal_miss_m"] = r6(d.horizontal_miss_m);
    b["vertical_miss_m"] = r6(d.vertical_miss_m);
    b["speed_mps"] = r6(d.speed_mps);
    b["encounter_angle_deg"] = r6(radToDeg(d.encounter_angle_rad));
    b["climb_deg"] = r6(radToDeg(d.climb_rad));
    b["motion_parameter"] = r6(d.motion == MotionType::kConstantTurn ? radToDeg(d.motion_parameter) : d.motion_parameter);
    b["d_min_m"] = r6(o.intruder_d_min_m[i]);
    intruders.push_back(b);
  }
  j["intruders"] = intruders;
  appendOutcomeJson(j, o, s, eval::nearCollision(rec, r_collision_fraction));
  return j;
}

std::string encounterJsonLine(const encounters::Encounter& e, const std::string& strategy, const SweepRecord& rec,
                              double r_collision_fraction) {
  return encounterJson(e, strategy, rec, r_collision_fraction).dump();
}

namespace {
// An encounter flown with every aircraft equipped adds its equipped pairs (and, with `own,all`, the ownship's
// d_min and loss with it alone equipped) to its line; a sweep of `own` writes none of it.
void appendEquipageJson(ordered_json& j, const SweepRecord& rec) {
  j["equipage"] = "all";
  j["equipped_pairs"] = rec.equipped_pairs;
  j["equipped_pair_losses"] = rec.equipped_pair_losses;
  j["equipped_pair_near_collisions"] = rec.equipped_pair_near_collisions;
  if (rec.has_own) j["own"] = {{"d_min_m", r6(rec.own_d_min_m)}, {"loss_of_separation", rec.own_loss_of_separation}};
}
}  // namespace

ordered_json sweepLineJson(const eval::SweepSpec& spec, const encounters::Encounter& e, const SweepRecord& r) {
  ordered_json j = encounterJson(e, spec.strategies[r.strategy], r, spec.model.r_collision_fraction);
  if (spec.equipage != eval::Equipage::kOwn) appendEquipageJson(j, r);
  return j;
}

eval::EncounterText encounterJsonLines(const eval::SweepSpec& spec) {
  return [&spec](const encounters::Encounter& e, std::span<const SweepRecord> records, std::string& out) {
    for (const SweepRecord& r : records) out.append(sweepLineJson(spec, e, r).dump()).append(1, '\n');
  };
}

ordered_json sweepSummaryJson(const eval::SweepSpec& spec, const std::vector<SweepRecord>& records) {
  ordered_json j;
  j["tool"] = "deconflict sweep";
  j["model_file"] = spec.model_file;
  j["seed"] = spec.seed;
  j["encounters"] = spec.encounters;
  // An interrupted sweep's summary is of the encounters done, 0 .. encounters_done - 1 (`sweep --resume` goes on).
  const eval::SweepSummary summary = eval::summarizeSweep(spec, records);
  j["complete"] = summary.complete;
  j["encounters_done"] = summary.encounters_done;
  j["strategies"] = spec.strategies;
  // Who flew the strategies: absent for `own` (the sweep's bytes as they always were), else `all` or `own,all`.
  if (!spec.right_of_way.empty()) j["right_of_way"] = spec.right_of_way;  // absent: each strategy's default
  // What every encounter flew with over the strategies' defaults: the model's, `--strategy-param`'s over them.
  if (sim::StrategyParams flown = spec.model.strategy_params; !spec.strategy_params.empty() || !flown.empty()) {
    eval::overlayStrategyParams(flown, spec.strategy_params);
    j["strategy_params"] = strategyParamsJson(flown);
  }
  if (spec.equipage != eval::Equipage::kOwn) {
    j["equipage"] = equipageText(spec);
    j["equipage_note"] =
        "all: every intruder flies its own instance of the strategy, its plan its scripted motion; the rates are the "
        "ownship's, and equipped_pairs counts every pair of the encounter (all are equipped)";
  }
  j["integration"] = integrationNote(spec.model.limits);
  const core::VolumeKind volume = spec.model.well_clear.kind;
  const std::string ratio_key = ratioKey(volume);
  appendVolumeDefinitions(j, spec.model);
  j["model"] = encounterModelJson(spec.model);
  // The world the encounters were flown in: what the strategies saw, the wind and the airframe's limits and lags;
  // only when it is not the ideal one (perfect sensing, still air, T_phi = T_theta = 0), so that a sweep of the
  // ideal world keeps its bytes. Absent means ideal.
  const bool lagged = spec.model.limits.t_phi_s > 0.0 || spec.model.limits.t_theta_s > 0.0;
  if (!spec.model.sensing.perfect() || !spec.sensing_override.empty()) {
    ordered_json sensing = sensingJson(spec.model.sensing);
    sensing["source"] = spec.sensing_override.empty() ? "model" : "--sensing";
    j["sensing"] = sensing;
  }
  if (!spec.model.wind.calm()) j["wind"] = windJson(spec.model.wind);
  if (lagged) j["limits"] = limitsJson(spec.model.limits);

  j["versus_none"] =
      "paired with none on the same encounters: induced = a loss where none kept separation, resolved = a loss of "
      "none where the strategy kept separation, closer = d_min below none's; rates of the encounters";
  j["risk_ratio_interval"] = std::string(eval::kPairedRiskRatioMethod);

  ordered_json per = ordered_json::array();
  for (const eval::StrategySummary& st : summary.per_strategy) {
    ordered_json s;
    s["strategy"] = st.strategy;
    s["provenance"] = st.provenance;
    if (st.strategy == "clairvoyant") s["note"] = "a bound, not deployable: it reads the intruders' true future motion";
    s["encounters"] = st.encounters;
    s["loss_of_separation"] = rateJson(st.loss_of_separation);
    s["near_collision"] = rateJson(st.near_collision);
    if (st.risk_ratio_vs_none) {
      ordered_json rj;
      rj["value"] = r6(st.risk_ratio_vs_none->value);
      rj["katz95"] = intervalJson(st.risk_ratio_vs_none->katz);
      s["risk_ratio_vs_none"] = rj;
    } else {
      s["risk_ratio_vs_none"] = nullptr;
    }
    // Against none on the same encounters; null when none was not flown (a sweep directory of an older build).
    appendVersusNoneJson(s, st.versus_none);
    s["d_min_m"] = percentilesJson(st.d_min_m);
    s[ratio_key] = percentilesJson(st.d_min_over_r_safe);
    ordered_json bc = ordered_json::object();
    for (std::size_t c = 1; c <= encounters::kMaxIntruders; ++c)
      if (st.by_intruder_count[c].encounters > 0) bc[std::to_string(c)] = groupJson(st.by_intruder_count[c], volume);
    s["by_intruder_count"] = bc;
    ordered_json bm = ordered_json::object();
    for (std::size_t t = 0; t < encounters::kMotionTypeCount; ++t) {
      ordered_json mj;
      mj["intruders"] = st.by_intruder_motion[t].intruders;
      mj["loss_of_separation"] = rateJson(st.by_intruder_motion[t].loss_of_separation);
      bm[std::string(encounters::toString(static_cast<MotionType>(t)))] = mj;
    }
    s["by_intruder_motion"] = bm;
    s["by_intruder_motion_note"] = "per intruder: loss of separation against that intruder";
    ordered_json by_phase;
    for (std::size_t p = 0; p < core::kReportedPhaseCount; ++p)
      by_phase[std::string(core::toString(static_cast<core::ReportedPhase>(p)))] = st.losses_by_phase_at_d_min[p];
    s["losses_by_phase_at_d_min"] = by_phase;
    s["losses_with_infeasible_samples"] = st.losses_with_infeasible_samples;
    const eval::ManoeuvreCost& c = st.manoeuvre_cost;
    s["manoeuvre_cost"] = {{"path_deviation_m", costJson(c.path_deviation_m)},
                           {"plan_offset_m", costJson(c.plan_offset_m)},
                           {"time_off_plan_s", costJson(c.time_off_plan_s)},
                           {"extra_distance_m", costJson(c.extra_distance_m)},
                           {"turn_effort_deg", costJson(c.turn_effort_deg)},
                           {"elevation_effort_deg_s", costJson(c.elevation_effort_deg_s)},
                           {"alerted_encounters", c.alerted_encounters},
                           {"first_alert_s_mean", optionalJson(c.first_alert_s_mean)}};
    s["manoeuvres"] = {{"encounters", rateJson(st.manoeuvred)},
                       {"path_deviation_m", costJson(st.manoeuvred_path_deviation_m)},
                       {"plan_offset_m", costJson(st.manoeuvred_plan_offset_m)}};
    ordered_json wj = ordered_json::array();
    for (const eval::WorstEncounter& w : st.worst) {
      ordered_json motions = ordered_json::array();
      for (const MotionType m : w.intruders) motions.push_back(std::string(encounters::toString(m)));
      wj.push_back({{"index", w.index},
                    {ratio_key, r6(w.d_min_over_r_safe)},
                    {"d_min_m", r6(w.d_min_m)},
                    {"r_safe_m", r6(w.r_safe_m)},
                    {"t_d_min_s", r6(w.t_d_min_s)},
                    {"intruders", motions},
                    {"phase_at_d_min", std::string(core::toString(w.phase_at_d_min))},
                    {"infeasible_samples", w.infeasible_samples}});
    }
    s["worst"] = wj;
    if (st.equipped_pairs) {
      const eval::EquippedPairStats& e = *st.equipped_pairs;
      s["equipped_pairs"] = {{"pairs", e.pairs},
                             {"loss_of_separation", rateJson(e.losses)},
                             {"near_collision", rateJson(e.near_collisions)},
                             {"encounters_with_loss", rateJson(e.encounters_with_loss)}};
    }
    if (st.own_against_all) {
      const eval::OwnAgainstAll& o = *st.own_against_all;
      s["own"] = {{"loss_of_separation", rateJson(o.own_loss_of_separation)},
                  {"near_collision", rateJson(o.own_near_collision)},
                  {"lost_by_both", o.lost_by_both},
                  {"lost_only_with_all", o.lost_only_all},
                  {"lost_only_with_own", o.lost_only_own}};
    }
    per.push_back(s);
  }
  j["per_strategy"] = per;
  return j;
}

namespace {
std::string fmt(const ordered_json& x, int decimals = 4) {
  if (x.is_number_integer() || x.is_number_unsigned()) return x.dump();
  return tableCell(x, decimals);
}

}  // namespace

std::string versusNoneCell(const ordered_json& s, const char* key) {
  if (!s.contains(key) || s[key].is_null()) return "-";
  const ordered_json& r = s[key];
  return r["count"].dump() + " (" + percentCell(r) + ")";
}

std::string riskRatioCell(const ordered_json& s) {
  if (!s.contains("risk_ratio") || s["risk_ratio"].is_null() || s["risk_ratio"]["value"].is_null()) return "-";
  const ordered_json& rr = s["risk_ratio"];
  std::string cell = fmt(rr["value"]);
  if (!rr["ci95"].is_null()) cell += " [" + fmt(rr["ci95"][0]) + ", " + fmt(rr["ci95"][1]) + "]";
  return cell;
}

std::string sweepSummaryMarkdown(const ordered_json& j) {
  std::string md;
  md += "# Sweep summary\n\n";
  if (!j["complete"].get<bool>()) {
    md += "**Incomplete**: " + j["encounters_done"].dump() + " of " + j["encounters"].dump() +
          " encounters done (the sweep was interrupted); `deconflict sweep --resume DIR` finishes it.\n\n";
  }
  // A volume other than the sphere: losses against it, the depth its well-clear ratio, near collision the NMAC's.
  const bool sphere = !j["model"].contains("well_clear");
  const std::string ratio_key = sphere ? "d_min_over_r_safe" : "well_clear_ratio";
  const std::string ratio_title = sphere ? "d_min/r_safe" : "well-clear ratio";
  md += "Model `" + j["model_file"].get<std::string>() + "` (" + j["model"]["name"].get<std::string>() + "), seed " +
        j["seed"].dump() + ", " + j["encounters"].dump() + " encounters. " + worldNote(j) +
        j["integration"].get<std::string>() + ". Rates with 95 % Wilson intervals; near collision: " +
        (sphere ? "d_min < " + fmt(j["model"]["r_collision_fraction"], 2) + " r_safe"
                : j["r_collision"].get<std::string>() + "; loss of separation: " +
                      j["loss_of_separation_definition"].get<std::string>()) +
        "." + (j.contains("right_of_way") ? " Right of way of es and es-robust: `" + j["right_of_way"].get<std::string>() + "`." : std::string()) +
        strategyParamsNote(j) +
        "\n\n";
  md += "| strategy | provenance | loss of separation | near collision | induced loss | risk ratio vs none [95 %] | " +
        ratio_title + " p01 | p05 | p50 |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : j["per_strategy"]) {
    md += "| " + s["strategy"].get<std::string>() + " | " + s["provenance"].get<std::string>() + " | " +
          percentCell(s["loss_of_separation"]) + " | " + percentCell(s["near_collision"]) + " | " +
          versusNoneCell(s, "induced_loss_of_separation") + " | " + riskRatioCell(s) + " | " +
          fmt(s[ratio_key]["p01"], 3) + " | " + fmt(s[ratio_key]["p05"], 3) + " | " +
          fmt(s[ratio_key]["p50"], 3) + " |\n";
  }
  if (j.contains("equipage")) {
    md += "\n## Every aircraft equipped\n\nEquipage `" + j["equipage"].get<std::string>() +
          "`: every intruder flies its own instance of the strategy, its plan its scripted motion; the rates above are "
          "the ownship's. Equipped pairs: every pair of an encounter (all are equipped), rates of the pairs; "
          "encounters with a losing pair, of the encounters.\n\n";
    md += "| strategy | pairs | pairs losing separation | pairs in near collision | encounters with a losing pair |\n"
          "|---|---|---|---|---|\n";
    for (const auto& s : j["per_strategy"]) {
      const auto& e = s["equipped_pairs"];
      md += "| " + s["strategy"].get<std::string>() + " | " + e["pairs"].dump() + " | " +
            percentCell(e["loss_of_separation"]) + " | " + percentCell(e["near_collision"]) + " | " +
            percentCell(e["encounters_with_loss"]) + " |\n";
    }
    if (j["per_strategy"].size() > 0 && j["per_strategy"][0].contains("own")) {
      md += "\n## `own` against `all` on the same encounters\n\nThe ownship's loss of separation and near collision "
            "with it alone equipped (`own`) and with every aircraft equipped (`all`), and the encounters lost by "
            "both, only with `all`, only with `own`.\n\n";
      md += "| strategy | loss own | loss all | near collision own | near collision all | lost by both | only all | only own |\n"
            "|---|---|---|---|---|---|---|---|\n";
      for (const auto& s : j["per_strategy"]) {
        const auto& o = s["own"];
        md += "| " + s["strategy"].get<std::string>() + " | " + percentCell(o["loss_of_separation"]) + " | " +
              percentCell(s["loss_of_separation"]) + " | " + percentCell(o["near_collision"]) + " | " +
              percentCell(s["near_collision"]) + " | " + o["lost_by_both"].dump() + " | " +
              o["lost_only_with_all"].dump() + " | " + o["lost_only_with_own"].dump() + " |\n";
      }
    }
  }
  if (j["per_strategy"].size() > 0 && j["per_strategy"][0].contains("risk_ratio") &&
      !j["per_strategy"][0]["risk_ratio"].is_null()) {
    md += "\n## Against none on the same encounters\n\nInduced: a loss where `none` kept separation; resolved: a loss "
          "of `none` that the strategy avoided; closer: d_min below none's. Rates of the encounters (95 % Wilson). "
          "Risk ratio: loss rate over none's, with the " +
          j["risk_ratio_interval"].get<std::string>() + ".\n\n";
    md += "| strategy | induced loss | resolved loss | lost by both | closer than none | risk ratio [95 %] |\n"
          "|---|---|---|---|---|---|\n";
    for (const auto& s : j["per_strategy"]) {
      md += "| " + s["strategy"].get<std::string>() + " | " + versusNoneCell(s, "induced_loss_of_separation") + " | " +
            versusNoneCell(s, "resolved_loss_of_separation") + " | " + s["risk_ratio"]["lost_by_both"].dump() + " | " +
            versusNoneCell(s, "closer_than_none") + " | " + riskRatioCell(s) + " |\n";
    }
  }
  md += "\n## Loss of separation by intruder count\n\n| strategy |";
  for (int c = 1; c <= static_cast<int>(encounters::kMaxIntruders); ++c)
    if (j["per_strategy"][0]["by_intruder_count"].contains(std::to_string(c))) md += " " + std::to_string(c) + " |";
  md += "\n|---|";
  for (int c = 1; c <= static_cast<int>(encounters::kMaxIntruders); ++c)
    if (j["per_strategy"][0]["by_intruder_count"].contains(std::to_string(c))) md += "---|";
  md += "\n";
  for (const auto& s : j["per_strategy"]) {
    md += "| " + s["strategy"].get<std::string>() + " |";
    for (const auto& [c, g] : s["by_intruder_count"].items())
      md += " " + percentCell(g["loss_of_separation"]) + " (n " + g["encounters"].dump() + ") |";
    md += "\n";
  }
  md += "\n## Loss of separation against an intruder, by its motion\n\n| strategy |";
  for (std::size_t t = 0; t < encounters::kMotionTypeCount; ++t)
    md += " " + std::string(encounters::toString(static_cast<MotionType>(t))) + " |";
  md += "\n|---|";
  for (std::size_t t = 0; t < encounters::kMotionTypeCount; ++t) md += "---|";
  md += "\n";
  for (const auto& s : j["per_strategy"]) {
    md += "| " + s["strategy"].get<std::string>() + " |";
    for (const auto& [name, g] : s["by_intruder_motion"].items()) md += " " + percentCell(g["loss_of_separation"]) + " |";
    md += "\n";
  }
  md += "\n## Losses by phase at the closest approach\n\n| strategy | nominal | avoiding | holding | recovering | with infeasible samples |\n|---|---|---|---|---|---|\n";
  for (const auto& s : j["per_strategy"]) {
    const auto& p = s["losses_by_phase_at_d_min"];
    md += "| " + s["strategy"].get<std::string>() + " | " + p["nominal"].dump() + " | " + p["avoiding"].dump() + " | " +
          p["holding"].dump() + " | " + p["recovering"].dump() + " | " + s["losses_with_infeasible_samples"].dump() +
          " |\n";
  }
  md += "\n## Manoeuvre cost (mean / p95)\n\nPath deviation is from the plan as the strategy re-times it; plan offset from the original plan's path, timing ignored (the same yardstick for every strategy).\n\n| strategy | path deviation m | plan offset m | time off plan s | extra distance m | turn effort deg | elevation effort deg s |\n|---|---|---|---|---|---|---|\n";
  for (const auto& s : j["per_strategy"]) {
    const auto& c = s["manoeuvre_cost"];
    auto two = [&](const char* k) { return fmt(c[k]["mean"], 1) + " / " + fmt(c[k]["p95"], 1); };
    md += "| " + s["strategy"].get<std::string>() + " | " + two("path_deviation_m") + " | " + two("plan_offset_m") +
          " | " + two("time_off_plan_s") +
          " | " + two("extra_distance_m") + " | " + two("turn_effort_deg") + " | " + two("elevation_effort_deg_s") + " |\n";
  }
  md += "\n## Manoeuvres: how often and how far\n\nAn encounter counts when any decision leaves the nominal phase; deviation and offset (mean / p95) over those encounters.\n\n| strategy | manoeuvred | path deviation m | plan offset m |\n|---|---|---|---|\n";
  for (const auto& s : j["per_strategy"]) {
    const auto& m = s["manoeuvres"];
    md += "| " + s["strategy"].get<std::string>() + " | " + percentCell(m["encounters"]) + " | " +
          fmt(m["path_deviation_m"]["mean"], 1) + " / " + fmt(m["path_deviation_m"]["p95"], 1) + " | " +
          fmt(m["plan_offset_m"]["mean"], 1) + " / " + fmt(m["plan_offset_m"]["p95"], 1) + " |\n";
  }
  for (const auto& s : j["per_strategy"]) {
    md += "\n## Worst " + std::to_string(s["worst"].size()) + " encounters, " + s["strategy"].get<std::string>() +
 " (deepest intrusion first)\n\n| index | " + ratio_title + " | d_min m | r_safe m | t_d_min s | intruders | phase | infeasible samples |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& w : s["worst"]) {
      std::string motions;
      for (const auto& m : w["intruders"]) motions += (motions.empty() ? "" : ", ") + m.get<std::string>();
      md += "| " + w["index"].dump() + " | " + fmt(w[ratio_key], 3) + " | " + fmt(w["d_min_m"], 3) + " | " + fmt(w["r_safe_m"], 1) + " | " +
            fmt(w["t_d_min_s"], 2) + " | " + motions + " | " + w["phase_at_d_min"].get<std::string>() + " | " +
            w["infeasible_samples"].dump() + " |\n";
    }
  }
  return md;
}

std::string equipageText(const eval::SweepSpec& spec) {
  if (spec.equipage == eval::Equipage::kOwn) return "own";
  return spec.with_own ? "own,all" : "all";
}

void parseEquipage(const std::string& text, eval::SweepSpec& spec, const std::string& option) {
  if (text == "own" || text == "all" || text == "own,all" || text == "all,own") {
    spec.equipage = text == "own" ? eval::Equipage::kOwn : eval::Equipage::kAll;
    spec.with_own = text.find(',') != std::string::npos;
    return;
  }
  throw std::invalid_argument(option + ": '" + text + "' is not own, all or own,all");
}

ordered_json sweepSettingsJson(const eval::SweepSpec& spec) {
  ordered_json j = {{"model_file", spec.model_file},
                    {"seed", spec.seed},
                    {"encounters", spec.encounters},
                    {"strategies", spec.strategies}};
  if (!spec.sensing_override.empty()) j["sensing_override"] = spec.sensing_override;  // `--sensing`
  if (spec.equipage != eval::Equipage::kOwn) j["equipage"] = equipageText(spec);     // absent: own
  if (!spec.right_of_way.empty()) j["right_of_way"] = spec.right_of_way;             // `--right-of-way`
  if (!spec.strategy_params.empty()) j["strategy_params"] = strategyParamsJson(spec.strategy_params);  // `--strategy-param`
  return j;
}

namespace {

namespace fs = std::filesystem;

// The checkpoint's files, beside the outputs; gone once the sweep is complete.
const fs::path kCheckpoint = "checkpoint";
const fs::path kState = kCheckpoint / "state.json";
const fs::path kRecords = kCheckpoint / "records.bin";
// Records are stored as the bytes of eval::SweepRecord (as MPI ranks send them): a checkpoint is resumed by the
// build that wrote it, and the size and format version guard against any other.
constexpr int kCheckpointFormat = 1;

void appendBytes(const fs::path& file, const char* data, std::size_t size) {
  std::ofstream f(file, std::ios::binary | std::ios::app);
  f.write(data, static_cast<std::streamsize>(size));
  f.close();
  if (!f) throw std::runtime_error(file.string() + ": could not write");
}

std::uintmax_t fileSize(const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t n = fs::file_size(file, ec);
  if (ec) throw std::runtime_error(file.string() + ": " + ec.message());
  return n;
}

}  // namespace

SweepDirectory::SweepDirectory(fs::path dir, SweepCheckpoint state) : dir_(std::move(dir)), state_(std::move(state)) {}

SweepDirectory SweepDirectory::create(const eval::SweepSpec& spec, const fs::path& dir) {
  createDirectories(dir / kCheckpoint);
  fs::copy_file(spec.model_file, dir / "encounter_model.yaml", fs::copy_options::overwrite_existing);
  writeText(dir / "encounters.jsonl", "");
  writeText(dir / kRecords, "");
  SweepCheckpoint state;
  state.spec = spec;
  SweepDirectory d(dir, std::move(state));
  d.writeState();
  return d;
}

void SweepDirectory::writeState() const {
  ordered_json j;
  j["tool"] = "deconflict sweep checkpoint";
  j["format"] = kCheckpointFormat;
  j["record_bytes"] = sizeof(SweepRecord);
  j["settings"] = sweepSettingsJson(state_.spec);
  j["encounters_done"] = state_.done;
  j["jsonl_bytes"] = state_.jsonl_bytes;
  j["records_bytes"] = state_.records_bytes;
  // Written aside and renamed: a kill leaves the old checkpoint or the new one, never half of one.
  const fs::path tmp = dir_ / kCheckpoint / "state.json.tmp";
  writeText(tmp, dumpJson(j));
  std::error_code ec;
  fs::rename(tmp, dir_ / kState, ec);
  if (ec) throw std::runtime_error((dir_ / kState).string() + ": could not write: " + ec.message());
}

SweepCheckpoint SweepDirectory::read(const fs::path& dir) {
  std::ifstream f(dir / kState);
  if (!f) {
    std::ifstream summary(dir / "summary.json");
    const ordered_json s = summary ? ordered_json::parse(summary, nullptr, false) : ordered_json();
    if (s.is_object() && s.value("complete", false))
      throw std::runtime_error(dir.string() + " holds a complete sweep; there is nothing to resume");
    throw std::runtime_error(dir.string() + " holds no interrupted sweep (no " + kState.string() + ")");
  }
  const ordered_json j = ordered_json::parse(f, nullptr, false);
  const auto bad = [&](const std::string& what) {
    return std::runtime_error((dir / kState).string() + ": " + what + "; start the sweep again");
  };
  if (j.is_discarded() || j.value("tool", "") != "deconflict sweep checkpoint") throw bad("not a sweep checkpoint");
  if (j.value("format", 0) != kCheckpointFormat || j.value("record_bytes", std::size_t{0}) != sizeof(SweepRecord))
    throw bad("written by another build of deconflict");
  SweepCheckpoint c;
  try {
    const ordered_json& settings = j.at("settings");
    c.spec.model_file = settings.at("model_file").get<std::string>();
    c.spec.seed = settings.at("seed").get<std::uint64_t>();
    c.spec.encounters = settings.at("encounters").get<std::uint64_t>();
    c.spec.strategies = settings.at("strategies").get<std::vector<std::string>>();
    c.spec.sensing_override = settings.value("sensing_override", std::string());
    parseEquipage(settings.value("equipage", std::string("own")), c.spec, "settings.equipage");
    c.spec.right_of_way = settings.value("right_of_way", std::string());
    if (settings.contains("strategy_params"))
      c.spec.strategy_params = strategyParamsOfJson(settings["strategy_params"], (dir / kState).string() + ": settings.strategy_params");
    c.done = j.at("encounters_done").get<std::uint64_t>();
    c.jsonl_bytes = j.at("jsonl_bytes").get<std::uintmax_t>();
    c.records_bytes = j.at("records_bytes").get<std::uintmax_t>();
  } catch (const ordered_json::exception& e) {
    throw bad(e.what());
  }
  c.spec.model = loadEncounterModel(dir / "encounter_model.yaml");
  if (c.done > c.spec.encounters || c.records_bytes != c.done * c.spec.strategies.size() * sizeof(SweepRecord))
    throw bad("its counts disagree");
  if (fileSize(dir / "encounters.jsonl") < c.jsonl_bytes || fileSize(dir / kRecords) < c.records_bytes)
    throw bad("its files are shorter than it says");
  c.records.resize(c.done * c.spec.strategies.size());
  std::ifstream r(dir / kRecords, std::ios::binary);
  r.read(reinterpret_cast<char*>(c.records.data()), static_cast<std::streamsize>(c.records_bytes));
  if (!r) throw bad("cannot read " + kRecords.string());
  return c;
}

SweepDirectory SweepDirectory::resume(const fs::path& dir) {
  SweepCheckpoint c = read(dir);
  // What a kill between two writes left beyond the checkpoint is flown again.
  fs::resize_file(dir / "encounters.jsonl", c.jsonl_bytes);
  fs::resize_file(dir / kRecords, c.records_bytes);
  return SweepDirectory(dir, std::move(c));
}

void SweepDirectory::append(std::uint64_t to, std::span<const SweepRecord> records, const std::string& text) {
  if (to < state_.done || to > state_.spec.encounters || records.size() != (to - state_.done) * state_.spec.strategies.size()) {
    deconflict::detail::throwPrecondition("io::SweepDirectory::append", "encounters [" + std::to_string(state_.done) + ", " +
                                                                std::to_string(to) + ") with " +
                                                                std::to_string(records.size()) + " records");
  }
  const std::size_t bytes = records.size() * sizeof(SweepRecord);
  appendBytes(dir_ / "encounters.jsonl", text.data(), text.size());
  appendBytes(dir_ / kRecords, reinterpret_cast<const char*>(records.data()), bytes);
  state_.records.insert(state_.records.end(), records.begin(), records.end());
  state_.done = to;
  state_.jsonl_bytes += text.size();
  state_.records_bytes += bytes;
  writeState();
}

ordered_json SweepDirectory::writeSummary() {
  const ordered_json summary = sweepSummaryJson(state_.spec, state_.records);
  writeText(dir_ / "summary.json", dumpJson(summary));
  writeText(dir_ / "summary.md", sweepSummaryMarkdown(summary));
  if (state_.done == state_.spec.encounters) fs::remove_all(dir_ / kCheckpoint);
  return summary;
}

ordered_json writeSweep(const eval::SweepSpec& spec, const std::vector<SweepRecord>& records, const std::string& jsonl,
                        const std::filesystem::path& out_dir) {
  SweepDirectory d = SweepDirectory::create(spec, out_dir);
  d.append(spec.encounters, records, jsonl);
  return d.writeSummary();
}

}  // namespace deconflict::io

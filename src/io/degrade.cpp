// degrade.json and degrade.md (include/deconflict/io/degrade.hpp).
#include <deconflict/io/degrade.hpp>
#include <deconflict/io/format.hpp>
#include <deconflict/io/strategy_params.hpp>
#include <deconflict/io/sweep.hpp>
#include <deconflict/io/world.hpp>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>

namespace deconflict::io {

namespace {
using ojson = nlohmann::ordered_json;

ojson rate(std::uint64_t k, std::uint64_t n, const eval::Interval& w) {
  return {{"count", k},
          {"rate", n ? roundedJson(static_cast<double>(k) / static_cast<double>(n)) : ojson(nullptr)},
          {"wilson95", ojson::array({roundedJson(w.lo), roundedJson(w.hi)})}};
}

std::string number(const ojson& j, const char* key, int decimals) {
  return tableCell(j.contains(key) ? j[key] : ojson(nullptr), decimals);
}

// One table row per strategy, the cells of each level from its result (`missing` where the level was not flown).
template <class Cells>
std::string strategyRows(const ojson& j, const char* missing, const Cells& cells) {
  std::string md;
  for (const auto& strategy : j["strategies"]) {
    md += "| " + strategy.get<std::string>() + " |";
    for (const auto& l : j["levels"]) {
      bool flown = false;
      for (const auto& r : j["results"])
        if (r["level"] == l["name"] && r["strategy"] == strategy) {
          md += cells(r);
          flown = true;
        }
      if (!flown) md += missing;
    }
    md += "\n";
  }
  return md;
}
}  // namespace

ojson degradeJson(const eval::DegradeSpec& spec, const eval::DegradeResult& result) {
  ojson j;
  j["tool"] = "deconflict degrade";
  j["model_file"] = spec.model_file;
  j["seed"] = spec.seed;
  j["encounters"] = spec.encounters;
  j["strategies"] = spec.strategies;
  // What every encounter flew with over the strategies' defaults (absent: none): the model's, --strategy-param's
  // over them.
  if (sim::StrategyParams flown = spec.model.strategy_params; !spec.strategy_params.empty() || !flown.empty()) {
    eval::overlayStrategyParams(flown, spec.strategy_params);
    j["strategy_params"] = strategyParamsJson(flown);
  }
  // Losses and near collisions against the model's volume, which a volume other than the sphere names (a sphere
  // degrade keeps its bytes).
  appendVolumeDefinitions(j, spec.model);
  if (spec.model.well_clear.kind == core::VolumeKind::kSphere) {
    j["r_collision_fraction"] = roundedJson(spec.model.r_collision_fraction);
  } else {
    ojson w = wellClearJson(spec.model.well_clear);
    w["nmac"] = wellClearJson(spec.model.nmac);
    j["well_clear"] = w;
  }
  const std::string depth = depthFigureKey(spec.model.well_clear.kind) + "_p50";
  ojson levels = ojson::array();
  for (const eval::DegradeLevel& l : spec.levels) {
    ojson lj;
    lj["name"] = l.name;
    lj["sensing"] = sensingJson(l.sensing);
    lj["wind"] = windJson(l.wind);
    lj["limits"] = limitsJson(l.limits);
    lj["integration"] = integrationNote(l.limits);
    levels.push_back(lj);
  }
  j["levels"] = levels;
  j["risk_ratio_interval"] = std::string(eval::kPairedRiskRatioMethod);
  ojson results = ojson::array();
  for (const eval::DegradeCell& c : result.cells) {
    ojson r;
    r["level"] = spec.levels[c.level].name;
    r["strategy"] = spec.strategies[c.strategy];
    r["encounters"] = c.encounters;
    r["loss_of_separation"] = rate(c.losses, c.encounters, c.loss_wilson95);
    r["near_collision"] = rate(c.near_collisions, c.encounters, eval::wilsonInterval(c.near_collisions, c.encounters));
    r[depth] = roundedJson(c.d_min_over_r_safe_p50);  // the summary's depth figure: the well-clear ratio off the sphere
    appendVersusNoneJson(r, c.versus_none);  // against none at the same level; null when none was not flown
    results.push_back(r);
  }
  j["results"] = results;
  // Only when interrupted, so that a complete run keeps its bytes.
  if (result.levels_done < spec.levels.size()) {
    j["complete"] = false;
    j["levels_done"] = result.levels_done;
  }
  return j;
}

eval::DegradeResult readDegradeProgress(const std::filesystem::path& dir, const eval::DegradeSpec& spec) {
  const std::filesystem::path file = dir / "degrade.json";
  std::ifstream f(file);
  if (!f) throw std::runtime_error(dir.string() + " holds no degrade.json: there is nothing to resume");
  ojson j;
  try {
    j = ojson::parse(f);
  } catch (const ojson::exception&) {
    throw std::runtime_error(file.string() + " is not JSON this program wrote");
  }
  if (j.value("complete", true))
    throw std::runtime_error(file.string() + " is a complete degrade; there is nothing to resume");
  // The settings (every key but the results and the progress) must be the ones this run would write.
  ojson recorded = j, asked = degradeJson(spec, {});
  for (ojson* o : {&recorded, &asked})
    for (const char* key : {"results", "complete", "levels_done"}) o->erase(key);
  if (recorded != asked)
    throw std::runtime_error("degrade --resume: " + file.string() + " was flown with other options (model, seed, "
                             "encounters, strategies, strategy parameters, levels, wind or lags); give the interrupted run's options");
  eval::DegradeResult done;
  done.levels_done = j.at("levels_done").get<std::size_t>();
  for (const auto& r : j.at("results")) {
    eval::DegradeCell c;
    c.level = static_cast<std::size_t>(std::find_if(spec.levels.begin(), spec.levels.end(), [&](const auto& l) {
                return l.name == r.at("level").get<std::string>();
              }) - spec.levels.begin());
    c.strategy = static_cast<std::size_t>(
        std::find(spec.strategies.begin(), spec.strategies.end(), r.at("strategy").get<std::string>()) -
        spec.strategies.begin());
    c.encounters = r.at("encounters").get<std::uint64_t>();
    c.losses = r.at("loss_of_separation").at("count").get<std::uint64_t>();
    c.near_collisions = r.at("near_collision").at("count").get<std::uint64_t>();
    c.loss_wilson95 = eval::wilsonInterval(c.losses, c.encounters);
    // Rounded as written: rewritten the same.
    c.d_min_over_r_safe_p50 = r.at(depthFigureKey(spec.model.well_clear.kind) + "_p50").get<double>();
    // The paired figures are functions of their counts: rebuilt from them, they are written the same.
    if (r.contains("risk_ratio") && r["risk_ratio"].is_object()) {
      c.versus_none = eval::versusNoneOf(c.encounters, r.at("risk_ratio").at("lost_by_both").get<std::uint64_t>(),
                                         r.at("induced_loss_of_separation").at("count").get<std::uint64_t>(),
                                         r.at("resolved_loss_of_separation").at("count").get<std::uint64_t>(),
                                         r.at("closer_than_none").at("count").get<std::uint64_t>());
    }
    done.cells.push_back(c);
  }
  return done;
}

std::string degradeMarkdown(const ojson& j) {
  std::string md = "# Loss of separation as the world gets harder\n\n";
  md += "Model `" + j["model_file"].get<std::string>() + "`, seed " + j["seed"].dump() + ", " +
        j["encounters"].dump() + " encounters per level, the same at every level. Loss of separation: " +
        (j.contains("loss_of_separation_definition") ? j["loss_of_separation_definition"].get<std::string>() +
                                                           "; near collision: " + j["r_collision"].get<std::string>()
                                                     : std::string("d_min < r_safe")) +
        ", on the true states; 95 % Wilson intervals." +
        strategyParamsNote(j) +
        "\n\n";
  md += "| level | sensing | position sigma h / v m | velocity sigma h / v m/s | latency s | update s | dropouts | "
        "range m | wind | T_phi s | T_theta s |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& l : j["levels"]) {
    const auto& s = l["sensing"];
    const auto& w = l["wind"];
    std::string wind = "none";
    if (w["speed_mps"].get<double>() != 0.0 || w["gust_sigma_h_mps"].get<double>() != 0.0 ||
        w["gust_sigma_v_mps"].get<double>() != 0.0) {
      wind = number(w, "speed_mps", 1) + " m/s, gusts " + number(w, "gust_sigma_h_mps", 2) + " / " +
             number(w, "gust_sigma_v_mps", 2) + " m/s, tau " + number(w, "gust_correlation_s", 1) + " s";
    }
    const std::string range = s["detection_range_m"].get<double>() == 0.0 ? "unlimited" : number(s, "detection_range_m", 0);
    md += "| " + l["name"].get<std::string>() + " | " + s["preset"].get<std::string>() + " | " +
          number(s, "position_sigma_h_m", 1) + " / " + number(s, "position_sigma_v_m", 1) +
          (s["position_sigma_per_km_m"].get<double>() != 0.0 ? " + " + number(s, "position_sigma_per_km_m", 1) + " per km" : "") +
          " | " + number(s, "velocity_sigma_h_mps", 2) + " / " + number(s, "velocity_sigma_v_mps", 2) + " | " +
          number(s, "latency_s", 1) + " | " + (s["update_period_s"].get<double>() == 0.0 ? "t_sam" : number(s, "update_period_s", 1)) +
          " | " + number(s, "dropout_probability", 3) + " + bursts " + number(s, "burst_probability", 3) + " x " +
          number(s, "burst_mean_s", 1) + " s | " + range + " | " + wind + " | " + number(l["limits"], "t_phi_s", 2) +
          " | " + number(l["limits"], "t_theta_s", 2) + " |\n";
  }
  md += "\n| strategy |";
  for (const auto& l : j["levels"]) md += " " + l["name"].get<std::string>() + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < j["levels"].size(); ++i) md += "---|";
  md += "\n";
  md += strategyRows(j, " not flown |", [](const ojson& r) { return " " + percentCell(r["loss_of_separation"]) + " |"; });
  if (!j.value("complete", true)) {
    md += "\n**Incomplete**: interrupted after " + j["levels_done"].dump() + " of " + std::to_string(j["levels"].size()) +
          " levels; the same command with `--resume` flies the others.\n";
  }
  // Against none at each level, when it was flown.
  bool paired = false;
  for (const auto& r : j["results"]) paired = paired || r.value("risk_ratio", ojson()).is_object();
  if (!paired) return md;
  md += "\nAgainst `none` on the same encounters at each level: induced losses (a loss where `none` kept separation), "
        "count and rate, and the paired risk ratio with its 95 % interval (" +
        j["risk_ratio_interval"].get<std::string>() + ").\n\n| strategy |";
  for (const auto& l : j["levels"]) md += " " + l["name"].get<std::string>() + " induced | risk ratio |";
  md += "\n|---|";
  for (std::size_t i = 0; i < j["levels"].size(); ++i) md += "---|---|";
  md += "\n";
  md += strategyRows(j, " not flown | - |", [](const ojson& r) {
    return " " + versusNoneCell(r, "induced_loss_of_separation") + " | " + riskRatioCell(r) + " |";
  });
  return md;
}

ojson writeDegrade(const eval::DegradeSpec& spec, const eval::DegradeResult& result,
                   const std::filesystem::path& out_dir) {
  const ojson j = degradeJson(spec, result);
  createDirectories(out_dir);
  writeText(out_dir / "degrade.json", dumpJson(j));
  writeText(out_dir / "degrade.md", degradeMarkdown(j));
  return j;
}

}  // namespace deconflict::io

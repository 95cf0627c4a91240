// The statistics of a sweep (include/deconflict/eval/sweep_summary.hpp), computed once for every rendering.
#include <deconflict/eval/sweep_summary.hpp>

#include <deconflict/strategies/registry.hpp>
#include <deconflict/types.hpp>

#include <algorithm>
#include <cmath>

namespace deconflict::eval {

Rate rateOf(std::uint64_t k, std::uint64_t n) noexcept {
  Rate r;
  r.count = k;
  r.n = n;
  if (n > 0) r.rate = static_cast<double>(k) / static_cast<double>(n);
  r.wilson95 = wilsonInterval(k, n);
  return r;
}

Percentiles percentilesOf(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  p.empty = false;
  p.min = v.front();
  p.max = v.back();
  for (std::size_t i = 0; i < kSummaryPercentiles.size(); ++i) p.at[i] = percentile(v, kSummaryPercentiles[i]);
  return p;
}

CostStats costStatsOf(const std::vector<double>& v) {
  CostStats c;
  c.mean = mean(v);
  if (v.empty()) return c;
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  c.p95 = percentile(sorted, 0.95);
  c.max = sorted.back();
  return c;
}

PairedRiskRatio pairedRiskRatio(std::uint64_t both, std::uint64_t induced, std::uint64_t resolved, double z) noexcept {
  PairedRiskRatio rr;
  const double with = static_cast<double>(both + induced), without = static_cast<double>(both + resolved);
  if (without == 0.0) return rr;  // none lost nothing: no ratio
  rr.value = with / without;
  if (with == 0.0) {
    // RR = 0 and ln RR undefined: the upper bound of the interval with half a loss in place of none (Haldane and
    // Anscombe's correction), the lower bound 0.
    const double half = 0.5;
    const double se = std::sqrt((half + static_cast<double>(resolved)) / (half * without));
    rr.ci95 = Interval{0.0, half / without * std::exp(z * se)};
    return rr;
  }
  const double se = std::sqrt(static_cast<double>(induced + resolved) / (with * without));
  rr.ci95 = Interval{*rr.value * std::exp(-z * se), *rr.value * std::exp(z * se)};
  return rr;
}

VersusNone versusNoneOf(std::uint64_t encounters, std::uint64_t both_lost, std::uint64_t induced,
                        std::uint64_t resolved, std::uint64_t closer) noexcept {
  VersusNone v;
  v.encounters = encounters;
  v.both_lost = both_lost;
  v.induced = rateOf(induced, encounters);
  v.resolved = rateOf(resolved, encounters);
  v.closer = rateOf(closer, encounters);
  v.risk_ratio = pairedRiskRatio(both_lost, induced, resolved);
  return v;
}

std::vector<std::string> withReference(std::vector<std::string> strategies) {
  if (std::find(strategies.begin(), strategies.end(), "none") == strategies.end()) strategies.emplace_back("none");
  return strategies;
}

namespace {

struct GroupAccumulator {
  std::uint64_t n = 0, los = 0, near = 0;
  std::vector<double> d_min_over_r_safe;
  GroupStats stats() const {
    GroupStats g;
    g.encounters = n;
    g.loss_of_separation = rateOf(los, n);
    g.near_collision = rateOf(near, n);
    std::vector<double> v = d_min_over_r_safe;
    std::sort(v.begin(), v.end());
    if (!v.empty()) g.d_min_over_r_safe_p50 = percentile(v, 0.5);
    return g;
  }
};

}  // namespace

SweepSummary summarizeSweep(const SweepSpec& spec, const std::vector<SweepRecord>& records) {
  const std::size_t strategies = spec.strategies.size();
  if (strategies == 0 ? !records.empty() : records.size() % strategies != 0) {
    detail::throwPrecondition("eval::summarizeSweep", std::to_string(records.size()) + " records of " +
                                                          std::to_string(strategies) +
                                                          " strategies are not whole encounters");
  }
  const double fraction = spec.model.r_collision_fraction;
  SweepSummary out;
  out.encounters_done = strategies == 0 ? 0 : records.size() / strategies;
  out.complete = out.encounters_done == spec.encounters;
  for (std::size_t k = 0; k < strategies; ++k)
    if (spec.strategies[k] == "none") out.none_index = k;

  // Rates of `none`, for the risk ratios.
  std::uint64_t none_n = 0, none_los = 0;
  if (out.none_index) {
    for (const auto& r : records)
      if (r.strategy == *out.none_index) {
        ++none_n;
        none_los += r.outcome.loss_of_separation ? 1 : 0;
      }
  }

  for (std::size_t k = 0; k < strategies; ++k) {
    std::vector<const SweepRecord*> rs;
    for (const auto& r : records)
      if (r.strategy == k) rs.push_back(&r);
    StrategySummary s;
    s.strategy = spec.strategies[k];
    if (!records.empty()) {
      // The provenance of a strategy does not depend on the scenario; any encounter builds it.
      const encounters::Encounter e = encounters::generateEncounter(spec.model, spec.seed, records.front().index);
      s.provenance = std::string(strategies::toString(makeSweepStrategy(spec, k, e.scenario)->provenance()));
    }
    GroupAccumulator all;
    std::vector<GroupAccumulator> by_count(encounters::kMaxIntruders + 1);
    std::array<std::uint64_t, encounters::kMotionTypeCount> motion_n{}, motion_los{};
    std::vector<double> d_min, d_ratio, dev, offset, off, extra, turn, elev, alert;
    std::vector<double> dev_manoeuvred, offset_manoeuvred;  // over the encounters where it left the plan
    for (const SweepRecord* r : rs) {
      const Outcome& o = r->outcome;
      const bool near = nearCollision(*r, fraction);
      for (GroupAccumulator* g : {&all, &by_count[r->intruders]}) {
        ++g->n;
        g->los += o.loss_of_separation ? 1 : 0;
        g->near += near ? 1 : 0;
        g->d_min_over_r_safe.push_back(o.well_clear_ratio);
      }
      for (std::size_t i = 0; i < r->intruders; ++i) {
        ++motion_n[r->motion[i]];
        motion_los[r->motion[i]] += o.intruder_loss[i] ? 1 : 0;
      }
      if (o.loss_of_separation) {
        ++s.losses_by_phase_at_d_min[static_cast<std::size_t>(o.phase_at_d_min)];
        s.losses_with_infeasible_samples += o.cost.infeasible_samples > 0 ? 1 : 0;
      }
      d_min.push_back(o.d_min_m);
      d_ratio.push_back(o.well_clear_ratio);
      dev.push_back(o.cost.max_path_deviation_m);
      offset.push_back(o.cost.max_plan_offset_m);
      if (o.cost.time_off_plan_s > 0.0) {
        dev_manoeuvred.push_back(o.cost.max_path_deviation_m);
        offset_manoeuvred.push_back(o.cost.max_plan_offset_m);
      }
      off.push_back(o.cost.time_off_plan_s);
      extra.push_back(o.cost.extra_distance_m);
      turn.push_back(o.cost.turn_effort_deg);
      elev.push_back(o.cost.elevation_effort_deg_s);
      if (o.cost.first_alert_s >= 0.0) alert.push_back(o.cost.first_alert_s);
    }
    s.encounters = all.n;
    s.loss_of_separation = rateOf(all.los, all.n);
    s.near_collision = rateOf(all.near, all.n);
    if (out.none_index && none_los > 0 && all.n > 0) s.risk_ratio_vs_none = riskRatio(all.los, all.n, none_los, none_n);
    s.d_min_m = percentilesOf(d_min);
    s.d_min_over_r_safe = percentilesOf(d_ratio);
    for (std::size_t c = 1; c <= encounters::kMaxIntruders; ++c) s.by_intruder_count[c] = by_count[c].stats();
    for (std::size_t t = 0; t < encounters::kMotionTypeCount; ++t)
      s.by_intruder_motion[t] = {motion_n[t], rateOf(motion_los[t], motion_n[t])};
    s.manoeuvre_cost = {costStatsOf(dev),   costStatsOf(offset), costStatsOf(off), costStatsOf(extra),
                        costStatsOf(turn),  costStatsOf(elev),   alert.size(),     std::nullopt};
    if (!alert.empty()) s.manoeuvre_cost.first_alert_s_mean = mean(alert);
    // How often it manoeuvres and how far when it does: on a model without real conflicts
    // (scenarios/encounters/near-miss.yaml), the nuisance rate.
    s.manoeuvred = rateOf(dev_manoeuvred.size(), all.n);
    s.manoeuvred_path_deviation_m = costStatsOf(dev_manoeuvred);
    s.manoeuvred_plan_offset_m = costStatsOf(offset_manoeuvred);

    // Deepest intrusions first (d_min / r_safe, the well-clear ratio of other volumes), so that a strategy's losses
    // are the ones listed whatever their r_safe.
    std::vector<const SweepRecord*> worst = rs;
    std::sort(worst.begin(), worst.end(), [](const SweepRecord* a, const SweepRecord* b) {
      const double da = a->outcome.well_clear_ratio, db = b->outcome.well_clear_ratio;
      if (da != db) return da < db;
      return a->index < b->index;
    });
    if (worst.size() > kWorstEncounters) worst.resize(kWorstEncounters);
    for (const SweepRecord* r : worst) {
      WorstEncounter w;
      w.index = r->index;
      w.d_min_over_r_safe = r->outcome.well_clear_ratio;
      w.d_min_m = r->outcome.d_min_m;
      w.r_safe_m = r->r_safe_m;
      w.t_d_min_s = r->outcome.t_d_min_s;
      for (std::size_t i = 0; i < r->intruders; ++i) w.intruders.push_back(static_cast<encounters::MotionType>(r->motion[i]));
      w.phase_at_d_min = r->outcome.phase_at_d_min;
      w.infeasible_samples = r->outcome.cost.infeasible_samples;
      s.worst.push_back(std::move(w));
    }

    if (spec.equipage == Equipage::kAll) {
      std::uint64_t pairs = 0, losses = 0, near_pairs = 0, encounters_lost = 0;
      std::uint64_t own_los = 0, own_near = 0, both = 0, only_all = 0, only_own = 0;
      for (const SweepRecord* r : rs) {
        pairs += r->equipped_pairs;
        losses += r->equipped_pair_losses;
        near_pairs += r->equipped_pair_near_collisions;
        encounters_lost += r->equipped_pair_losses > 0 ? 1 : 0;
        const bool own_lost = r->own_loss_of_separation, all_lost = r->outcome.loss_of_separation;
        own_los += own_lost ? 1 : 0;
        own_near += r->own_d_min_m < fraction * r->r_safe_m ? 1 : 0;
        both += own_lost && all_lost ? 1 : 0;
        only_all += all_lost && !own_lost ? 1 : 0;
        only_own += own_lost && !all_lost ? 1 : 0;
      }
      s.equipped_pairs = EquippedPairStats{pairs, rateOf(losses, pairs), rateOf(near_pairs, pairs),
                                           rateOf(encounters_lost, all.n)};
      if (spec.with_own)
        s.own_against_all = OwnAgainstAll{rateOf(own_los, all.n), rateOf(own_near, all.n), both, only_all, only_own};
    }

    // Paired with `none`: the records of one encounter are consecutive, in the spec's strategy order.
    if (out.none_index) {
      std::uint64_t both = 0, induced = 0, resolved = 0, closer = 0;
      for (std::size_t e = 0; e < out.encounters_done; ++e) {
        const SweepRecord& mine = records[e * strategies + k];
        const SweepRecord& ref = records[e * strategies + *out.none_index];
        if (mine.index != ref.index || mine.strategy != k || ref.strategy != *out.none_index) {
          detail::throwPrecondition("eval::summarizeSweep", "record " + std::to_string(e * strategies + k) +
                                                                " is not in (index, strategy) order");
        }
        const bool lost = mine.outcome.loss_of_separation, ref_lost = ref.outcome.loss_of_separation;
        both += lost && ref_lost ? 1 : 0;
        induced += lost && !ref_lost ? 1 : 0;
        resolved += !lost && ref_lost ? 1 : 0;
        closer += mine.outcome.d_min_m < ref.outcome.d_min_m ? 1 : 0;
      }
      s.versus_none = versusNoneOf(out.encounters_done, both, induced, resolved, closer);
    }
    out.per_strategy.push_back(std::move(s));
  }
  return out;
}

}  // namespace deconflict::eval

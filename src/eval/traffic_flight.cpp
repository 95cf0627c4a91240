// A scenario's traffic flown through the traffic engine, and its summary (include/deconflict/eval/traffic.hpp).
#include <deconflict/eval/traffic.hpp>

#include <deconflict/strategies/registry.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#if DECONFLICT_HAVE_TBB
#include <tbb/cache_aligned_allocator.h>
#include <tbb/enumerable_thread_specific.h>
#endif

namespace deconflict::eval {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Decision times go into log2 bins, 8 per octave (a bin is 9 % wide), from 1 ns to 2^40 ns (18 minutes).
constexpr int kBinsPerOctave = 8;
constexpr std::size_t kBins = 40 * kBinsPerOctave;
// A near collision: below this fraction of r_safe.
constexpr double kNmacFraction = 0.1;
// Pairs are measured to this many r_safe by default: wide enough to report the minimum separation of a flight that
// keeps its aircraft apart, narrow enough to keep the pairs few.
constexpr double kDefaultPairRange = 4.0;

using Histogram = std::array<std::uint32_t, kBins>;  // 1.3 kB per thread; 4e9 decisions per thread at most
using MergedHistogram = std::array<std::uint64_t, kBins>;

// The decision times of a flight: one histogram per thread that decides, summed at the end (a sum does not depend
// on which thread counted what). One per thread rather than one per aircraft: the bin counted is then in the
// deciding thread's cache, not in a 1.3 kB table of the aircraft's own.
class DecisionTimes {
 public:
  Histogram& local() {
#if DECONFLICT_HAVE_TBB
    return per_thread_.local();
#else
    return one_;
#endif
  }
  MergedHistogram merged() const {
    MergedHistogram m{};
    const auto add = [&](const Histogram& h) {
      for (std::size_t b = 0; b < kBins; ++b) m[b] += h[b];
    };
#if DECONFLICT_HAVE_TBB
    for (const Histogram& h : per_thread_) add(h);
#else
    add(one_);
#endif
    return m;
  }

 private:
#if DECONFLICT_HAVE_TBB
  tbb::enumerable_thread_specific<Histogram, tbb::cache_aligned_allocator<Histogram>, tbb::ets_key_per_instance>
      per_thread_{Histogram{}};
#else
  Histogram one_{};
#endif
};

// A strategy whose decisions are timed (their wall time into the deciding thread's histogram; allocation-free once
// each thread has its histogram).
class TimedPilot final : public sim::Pilot {
 public:
  TimedPilot(sim::Pilot& inner, DecisionTimes& times) : inner_(inner), times_(times) {}
  core::StrategyOutput decide(const core::StrategyInput& input) override {
    const auto start = std::chrono::steady_clock::now();
    core::StrategyOutput out = inner_.decide(input);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
    const double bin = std::floor(kBinsPerOctave * std::log2(std::max(ns, 1.0)));
    ++times_.local()[static_cast<std::size_t>(std::clamp(bin, 0.0, static_cast<double>(kBins - 1)))];
    return out;
  }
  core::PlanSample plannedAt(double t_s) const noexcept override { return inner_.plannedAt(t_s); }
  bool readsTruth() const noexcept override { return inner_.readsTruth(); }

 private:
  sim::Pilot& inner_;
  DecisionTimes& times_;
};

// The q-quantile of the merged histograms, in microseconds (the geometric middle of its bin).
double quantileUs(const MergedHistogram& h, double q) {
  const std::uint64_t total = std::accumulate(h.begin(), h.end(), std::uint64_t{0});
  if (total == 0) return 0.0;
  const auto target = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total)));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += h[b];
    if (seen >= std::max<std::uint64_t>(target, 1)) return std::exp2((static_cast<double>(b) + 0.5) / kBinsPerOctave) / 1e3;
  }
  return std::exp2(static_cast<double>(kBins) / kBinsPerOctave) / 1e3;
}

// Arrivals, distances flown and the trace, at every observed node.
class Progress final : public sim::TrafficObserver {
 public:
  Progress(std::vector<AircraftOutcome>& outcomes, const std::vector<std::size_t>& listed,
           const std::vector<core::PlannedPath>& plans, std::vector<double> arrival_radius, const TrafficFlightOptions& o)
      : outcomes_(outcomes), listed_(listed), radius_(std::move(arrival_radius)), options_(o),
        previous_(listed.size(), Vec3::Zero()), end_t_(listed.size(), 0.0) {
    // Each route's end, read at every node: kept here rather than behind each plan's route pointer.
    ends_.reserve(plans.size());
    for (const core::PlannedPath& plan : plans) ends_.push_back(plan.routeEnd());
    const std::size_t n = listed.size();
    aircraft_every_ = o.trace_max_aircraft == 0 ? n + 1 : std::max<std::size_t>(1, (n + o.trace_max_aircraft - 1) / o.trace_max_aircraft);
  }
  void onTrafficNode(const sim::TrafficNodeView& v) override {
    for (std::size_t a = 0; a < v.equipped; ++a) {
      AircraftOutcome& out = outcomes_[listed_[a]];
      const Vec3& p = v.position_m[a];
      if (!first_ && !out.arrived) out.flown_m += (p - previous_[a]).norm();
      previous_[a] = p;
      if (!out.arrived) end_t_[a] = v.t_s;
      if (out.has_destination && !out.arrived && (p - ends_[a]).norm() <= radius_[a]) {
        out.arrived = true;
        out.arrival_s = v.t_s;
      }
    }
    first_ = false;
    if (options_.sink == nullptr || options_.trace_every_samples == 0) return;
    if (!v.final && (!v.at_sample || v.sample % static_cast<long>(options_.trace_every_samples) != 0)) return;
    for (std::size_t a = 0; a < v.position_m.size(); ++a) {
      if (listed_[a] % aircraft_every_ != 0) continue;
      TrafficTraceRow row;
      row.t_s = v.t_s;
      row.aircraft = static_cast<int>(listed_[a]);
      row.position_m = v.position_m[a];
      row.velocity_mps = v.velocity_mps[a];
      row.equipped = a < v.equipped;
      if (row.equipped) {
        row.phase = v.decision[a].reported();
        row.neighbours = static_cast<int>(v.neighbours[a]);
      }
      options_.sink->write(row);
    }
  }
  double flownUntil(std::size_t a) const noexcept { return end_t_[a]; }

 private:
  std::vector<AircraftOutcome>& outcomes_;
  const std::vector<std::size_t>& listed_;  // engine index -> place in the aircraft: list
  std::vector<Vec3> ends_;  // per equipped aircraft, its route's end
  std::vector<double> radius_;
  const TrafficFlightOptions& options_;
  std::vector<Vec3> previous_;
  std::vector<double> end_t_;
  std::size_t aircraft_every_ = 1;
  bool first_ = true;
};

// The aircraft: list of a scenario; an ownship: + intruders: scenario as its one equipped aircraft and scripted ones.
std::vector<sim::AircraftSpec> aircraftOf(const sim::Scenario& s) {
  if (!s.aircraft.empty()) return s.aircraft;
  std::vector<sim::AircraftSpec> list(1);
  list[0].id = s.ownship.id;
  list[0].own = s.ownship;
  list[0].limits = s.limits;
  for (const sim::IntruderSpec& b : s.intruders) {
    sim::AircraftSpec a;
    a.id = b.id;
    a.scripted = true;
    a.motion = b.motion;
    list.push_back(std::move(a));
  }
  return list;
}

}  // namespace

TrafficSummary flyScenarioTraffic(const sim::Scenario& scenario, const TrafficFlightOptions& options,
                                  const sim::IntegrationPolicy& policy) {
  scenario.validate();
  sim::Scenario listed_scenario = scenario;
  listed_scenario.aircraft = aircraftOf(scenario);
  const std::vector<sim::AircraftSpec>& list = listed_scenario.aircraft;
  auto strategies = strategies::makeStrategies(listed_scenario, options.strategy);

  // Engine order: the equipped aircraft, then the scripted ones, each in list order.
  std::vector<std::size_t> listed;
  for (std::size_t i = 0; i < list.size(); ++i)
    if (!list[i].scripted) listed.push_back(i);
  const std::size_t equipped = listed.size();
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i].scripted) listed.push_back(i);

  const model::WindField wind = scenario.windField();
  DecisionTimes times;
  std::vector<TimedPilot> timed;  // contiguous: the engine holds pointers into it, so it is never reallocated
  timed.reserve(equipped);
  std::vector<sim::EquippedAircraft> flying;
  std::vector<sim::IntruderSpec> scripted;
  std::vector<core::PlannedPath> plans;
  std::vector<double> radius;
  TrafficSummary sum;
  sum.outcomes.resize(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const sim::AircraftSpec& a = list[listed[k]];
    AircraftOutcome& out = sum.outcomes[listed[k]];
    out.id = a.id;
    out.equipped = k < equipped;
    if (k >= equipped) {
      scripted.push_back({.id = a.id, .motion = a.motion, .present_s = {}, .record_uncertainty = {}});
      continue;
    }
    timed.emplace_back(*strategies[k], times);
    sim::EquippedAircraft e;
    e.initial.position_m = a.own.position_m;
    e.initial.speed_mps = a.own.velocity_mps.norm();
    e.initial.heading_rad = headingOf(a.own.velocity_mps);
    e.initial.elevation_rad = elevationOf(a.own.velocity_mps);
    e.limits = a.limits;
    e.pilot = &timed.back();
    e.sensing = &scenario.sensing;
    flying.push_back(e);
    plans.push_back(a.plan());
    radius.push_back(a.arrival_radius_m);
    out.has_destination = plans.back().isRoute();
  }

  sim::Traffic traffic;
  traffic.equipped = flying;
  traffic.scripted = scripted;
  traffic.t_sam_s = scenario.t_sam_s;
  traffic.duration_s = scenario.duration_s;
  traffic.wind = &wind;
  traffic.seed = scenario.seed;
  traffic.conflict_range_m = scenario.traffic.conflict_range_m;
  traffic.max_neighbours = scenario.traffic.max_neighbours;
  traffic.threads = options.threads;

  const double r_safe = scenario.guidance.avoidance.r_safe_m;
  const double range = options.pair_range_m > 0.0 ? std::max(options.pair_range_m, r_safe) : kDefaultPairRange * r_safe;
  sim::TrafficSeparationObserver separation(list.size(), r_safe, range);
  Progress progress(sum.outcomes, listed, plans, radius, options);
  sim::TrafficObserver* observers[] = {&separation, &progress};
  const auto start = std::chrono::steady_clock::now();
  sim::flyTraffic(traffic, policy, observers);
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  sum.strategy = options.strategy;
  sum.aircraft = list.size();
  sum.equipped = equipped;
  sum.scripted = list.size() - equipped;
  sum.r_safe_m = r_safe;
  sum.integration = policy.describe();
  sum.simulated_s = scenario.duration_s;
  for (int k = 0; k < 3; ++k) {
    const auto kind = static_cast<sim::PairKind>(k);
    PairKindSummary& p = sum.by_kind[static_cast<std::size_t>(k)];
    p.min_separation_m = separation.minimum(kind).d_m;
    p.los_pairs = separation.count(kind, r_safe);
    p.nmac_pairs = separation.count(kind, kNmacFraction * r_safe);
  }
  for (sim::PairKind kind : {sim::PairKind::kEquippedEquipped, sim::PairKind::kEquippedScripted}) {
    const PairKindSummary& p = sum.by_kind[static_cast<std::size_t>(kind)];
    sum.min_separation_m = std::min(sum.min_separation_m, p.min_separation_m);
    sum.los_pairs += p.los_pairs;
    sum.nmac_pairs += p.nmac_pairs;
  }
  for (const sim::TrafficSeparationObserver::Loss& l : separation.losses()) {
    std::size_t a = listed[static_cast<std::size_t>(l.a)], b = listed[static_cast<std::size_t>(l.b)];
    if (a > b) std::swap(a, b);
    sum.losses.push_back({list[a].id, list[b].id, l.kind, l.d_min_m, l.t_d_min_s, l.first_s,
                          l.d_min_m < kNmacFraction * r_safe});
  }
  std::sort(sum.losses.begin(), sum.losses.end(), [&](const TrafficLoss& x, const TrafficLoss& y) {
    return std::make_pair(x.first_s, x.a + "\n" + x.b) < std::make_pair(y.first_s, y.a + "\n" + y.b);
  });

  const MergedHistogram merged = times.merged();
  double extra_d = 0.0, extra_t = 0.0;
  for (std::size_t k = 0; k < list.size(); ++k) {
    AircraftOutcome& out = sum.outcomes[listed[k]];
    out.d_min_m = separation.aircraftDMin(k);
    if (k >= equipped) continue;
    out.flight_s = progress.flownUntil(k);
    sum.flight_hours += out.flight_s / 3600.0;  // the flight starts at t = 0
    if (out.has_destination) out.route_s = plans[k].routeDuration();
    if (!out.has_destination) {
      ++sum.without_destination;
    } else if (out.arrived) {
      ++sum.arrived;
      const double length = plans[k].routeDuration() * plans[k].speed();
      out.extra_distance_m = out.flown_m - length;
      out.extra_time_s = out.arrival_s - plans[k].routeDuration();
      extra_d += out.extra_distance_m;
      extra_t += out.extra_time_s;
      sum.last_arrival_s = std::max(sum.last_arrival_s, out.arrival_s);
      sum.max_arrival_ratio = std::max(sum.max_arrival_ratio, out.arrival_s / plans[k].routeDuration());
    } else {
      ++sum.not_arrived;
    }
  }
  sum.decisions = static_cast<std::size_t>(std::accumulate(merged.begin(), merged.end(), std::uint64_t{0}));
  sum.agent_decision_p50_us = quantileUs(merged, 0.5);
  sum.agent_decision_p99_us = quantileUs(merged, 0.99);
  sum.los_per_flight_hour = sum.flight_hours > 0.0 ? static_cast<double>(sum.los_pairs) / sum.flight_hours : 0.0;
  if (sum.arrived > 0) {
    sum.mean_extra_distance_m = extra_d / static_cast<double>(sum.arrived);
    sum.mean_extra_time_s = extra_t / static_cast<double>(sum.arrived);
  }
  return sum;
}

}  // namespace deconflict::eval

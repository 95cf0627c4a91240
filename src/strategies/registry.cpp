#include <deconflict/strategies/baselines.hpp>
#include <deconflict/strategies/clairvoyant.hpp>
#include <deconflict/strategies/es.hpp>
#include <deconflict/strategies/es_robust.hpp>
#include <deconflict/strategies/registry.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace deconflict::strategies {

namespace {
struct Entry {
  std::string_view name;
  std::unique_ptr<Strategy> (*make)(const StrategyContext&);
};

template <class T>
std::unique_ptr<Strategy> make(const StrategyContext& context) {
  return std::make_unique<T>(context);
}

// Display order.
constexpr Entry kEntries[] = {
    {"es", &make<EsStrategy>},
    {"es-robust", &make<EsRobustStrategy>},
    {"fftc", &make<FftcStrategy>},
    {"dapf", &make<DapfStrategy>},
    {"orca", &make<OrcaStrategy>},
    {"mvp", &make<MvpStrategy>},
    {"none", &make<PlanFollower>},
    {"clairvoyant", &make<ClairvoyantStrategy>},
};
}  // namespace

std::string_view toString(Provenance p) noexcept {
  switch (p) {
    case Provenance::kPublished: return "published";
    case Provenance::kReconstructed: return "reconstructed";
    case Provenance::kOurs: return "ours";
    case Provenance::kBound: return "bound";
    case Provenance::kUser: return "user";
  }
  return "?";
}

std::vector<std::string_view> strategyNames() {
  std::vector<std::string_view> names;
  for (const Entry& e : kEntries) names.push_back(e.name);
  return names;
}

StrategyContext contextFor(const sim::Scenario& s) {
  StrategyContext c;
  c.plan = s.ownship.plan();
  c.guidance = s.guidance;
  c.limits = s.limits;
  c.max_intruders = s.intruders.size();
  c.strategy_params = s.strategy_params;
  c.sensor_accuracy = sim::nominalAccuracy(s.sensing);
  c.wind_estimate_mps = s.wind.velocity_mps;
  c.well_clear = s.separationVolume();
  c.intruder_truth = s.intruders;
  c.horizon_s = s.duration_s;
  c.wind_truth = s.wind;
  c.wind_seed = s.seed;
  return c;
}

std::unique_ptr<Strategy> makeStrategy(std::string_view name, const StrategyContext& context) {
  for (const Entry& e : kEntries)
    if (e.name == name) return e.make(context);
  std::string known;
  for (const Entry& e : kEntries) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw std::invalid_argument("unknown strategy '" + std::string(name) + "' (known: " + known + ")");
}

std::unique_ptr<Strategy> makeStrategy(std::string_view name, const sim::Scenario& scenario) {
  return makeStrategy(name, contextFor(scenario));
}

}  // namespace deconflict::strategies

namespace deconflict::strategies {

std::size_t tracksForNeighbours(std::size_t neighbours, double t_sam_s, double drop_after_s, std::size_t others) {
  if (!(t_sam_s > 0.0 && drop_after_s >= 0.0 && std::isfinite(drop_after_s))) {
    throw std::invalid_argument("tracksForNeighbours: t_sam_s = " + std::to_string(t_sam_s) +
                                " and drop_after_s = " + std::to_string(drop_after_s) + " must be > 0 and >= 0");
  }
  // In doubles first: a drop time of years (an absurd update period times five) would overflow the product, and no
  // tracker can hold more tracks than there are other aircraft to track.
  const double decisions = std::ceil(drop_after_s / t_sam_s) + 1.0;
  const double tracks = static_cast<double>(neighbours) * decisions;
  if (!(tracks < std::min(static_cast<double>(others), 0x1p53))) return others;  // below 2^53 the product is exact
  return neighbours * static_cast<std::size_t>(decisions);
}

StrategyContext contextForAircraft(const sim::Scenario& s, const sim::AircraftSpec& a, std::size_t max_intruders,
                                   int aircraft_number) {
  StrategyContext c;
  c.aircraft_number = aircraft_number;
  c.plan = a.plan();
  c.guidance = s.guidance;
  c.limits = a.limits;
  c.max_intruders = max_intruders;
  c.strategy_params = s.strategy_params;
  c.sensor_accuracy = sim::nominalAccuracy(s.sensing);
  c.wind_estimate_mps = s.wind.velocity_mps;
  c.well_clear = s.separationVolume();
  c.horizon_s = s.duration_s;
  return c;
}

std::vector<std::unique_ptr<Strategy>> makeStrategies(const sim::Scenario& s, std::string_view default_name) {
  std::vector<std::unique_ptr<Strategy>> out;
  if (s.aircraft.empty()) {
    out.push_back(makeStrategy(default_name, s));
    return out;
  }
  const std::size_t equipped = s.equippedCount();
  if (equipped == 1) {
    // The single-ownship flight: the ownship (the list's equipped aircraft) against the scripted ones.
    for (const sim::AircraftSpec& a : s.aircraft) {
      if (a.scripted) continue;
      StrategyContext c = contextFor(s);
      c.plan = a.plan();
      c.limits = a.limits;
      out.push_back(makeStrategy(a.strategy.empty() ? default_name : std::string_view(a.strategy), c));
    }
    return out;
  }
  // What one aircraft may be shown at once: every other, or the cap; the tracks that makes.
  const std::size_t shown = s.traffic.max_neighbours == 0 ? s.aircraft.size() - 1
                                                          : std::min(s.traffic.max_neighbours, s.aircraft.size() - 1);
  // es-robust keys its tracks by id and keeps them after the neighbour has gone (for its own drop time: its parameter,
  // or five of the sensor's update periods, scenario-wide, read once from the first es-robust aircraft's context);
  // the others index what they are shown by its place in the input, so the neighbours shown at once is all they need.
  std::optional<std::size_t> tracks;
  int number = 0;  // the engine's: equipped aircraft in list order
  for (const sim::AircraftSpec& a : s.aircraft) {
    if (a.scripted) continue;
    const std::string_view name = a.strategy.empty() ? default_name : std::string_view(a.strategy);
    if (name == "clairvoyant") {
      throw std::invalid_argument("clairvoyant cannot fly " + std::to_string(equipped) +
                                  " equipped aircraft: it needs every aircraft's future, and equipped aircraft choose "
                                  "theirs as they fly (aircraft \"" + a.id + "\"); give it one equipped aircraft");
    }
    StrategyContext c = contextForAircraft(s, a, shown, number++);
    if (name == "es-robust" && s.traffic.max_neighbours != 0) {
      if (!tracks) {
        tracks = tracksForNeighbours(shown, s.t_sam_s, EsRobustParams::fromContext(c).tracker.drop_after_s,
                                     s.aircraft.size() - 1);
      }
      c.max_intruders = *tracks;
    }
    out.push_back(makeStrategy(name, c));
  }
  return out;
}

}  // namespace deconflict::strategies

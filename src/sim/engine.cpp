// The flight engine (include/deconflict/sim/engine.hpp, traffic.hpp): the one sample loop over every aircraft of a
// flight, the integration policy and the continuous closest approach between observed nodes.
#include <deconflict/core/roots.hpp>
#include <deconflict/sim/engine.hpp>
#include <deconflict/sim/random.hpp>
#include <deconflict/sim/traffic.hpp>

#include <deconflict/bounds.hpp>
#include <deconflict/recorded.hpp>

#include "spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#if DECONFLICT_HAVE_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace deconflict::sim {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Regula falsi with the Illinois modification converges superlinearly on the smooth range rate; 60 iterations
// is far beyond what kApproachTimeTolerance needs and only bounds a pathological case.
constexpr int kMaxRootIterations = 60;
// steps_per_sample * step_s must be t_sam to this relative tolerance (decimal round-off of 1 / 0.01 is ~1e-16).
constexpr double kWholeStepsTolerance = 1e-9;
// A pair whose closest approach between two nodes falls below the pair range is within range + 2 v_max dt at the
// interval's end, v_max the largest ground speed over the interval. The speeds are known at the nodes only: within
// one interval (at most t_sam, 1 s by default) the model changes speed by at most its acceleration limit (5 m/s
// against 40 m/s and more) and a scripted intruder by its own acceleration, so 25 % covers both with room.
constexpr double kSpeedMargin = 1.25;
// Up to this many aircraft a decision's neighbours are found by a scan of the snapshot rather than the spatial index:
// the same neighbours (the same squared distances tested against the same radius), without building the index at
// each sample (27 cells probed per query and a counting sort per build cost more than a few dozen distances).
constexpr std::size_t kScanNeighboursUpTo = 32;
// The pair pass works in chunks of this many aircraft (its unit of work on threads; any size gives the same events).
constexpr std::size_t kPairChunk = 256;
// Room for this many pair events per aircraft of a chunk and node before the chunk's list grows, allocating (pairs
// within the pair range are few: as the separation observer's table, it grows only past 2 per aircraft).
constexpr std::size_t kPairEventsPerAircraft = 2;

// R . V_rel: its sign is the sign of the range rate.
double rangeRateTimesRange(const Vec3& own_p, const Vec3& own_v, const Vec3& b_p, const Vec3& b_v) noexcept {
  return (b_p - own_p).dot(b_v - own_v);
}

struct Approach {
  double u = 0.0;  // time after the interval start
  double distance_m = kInfinity;
};

// One aircraft over an interval: an equipped one as the interval's integration flies it from its start (commands
// set), a scripted one in closed form.
struct Mover {
  const model::FixedWing* start = nullptr;
  const model::IntruderMotion* motion = nullptr;
};

void moverAt(const Mover& m, double step_s, double t_start, double u, const model::WindField* wind, Vec3& p,
             Vec3& v) noexcept {
  if (m.start != nullptr) {
    const model::FixedWing w = model::flownAhead(*m.start, step_s, u);
    p = w.state().position_m;
    v = w.groundVelocity();
  } else {
    core::IntruderState b;
    trueIntruderState(*m.motion, wind, t_start + u, b);
    p = b.position_m;
    v = b.velocity_mps;
  }
}

// The closest approach of b to a inside an interval of length `span_s` that starts at t_start, given the range-rate
// signs at both ends: the root of R . V_rel, every trial state flown from the interval start exactly as the
// integration flies it; the nearest trial point is the approach. The one closest-approach refinement of the code.
Approach refineApproach(const Mover& a, const Mover& b, double step_s, double t_start, double span_s,
                        const model::WindField* wind, double g0, double g1) noexcept {
  Approach best;
  auto rate = [&](double u) noexcept {
    Vec3 a_p, a_v, b_p, b_v;
    moverAt(a, step_s, t_start, u, wind, a_p, a_v);
    moverAt(b, step_s, t_start, u, wind, b_p, b_v);
    const Vec3 r = b_p - a_p;
    const double distance = r.norm();
    if (distance < best.distance_m) {
      best.distance_m = distance;
      best.u = u;
    }
    return r.dot(b_v - a_v);
  };
  core::illinois(rate, {0.0, g0, span_s, g1},
                 [](const core::Bracket& b) noexcept { return b.x_pos - b.x_neg <= kApproachTimeTolerance; },
                 kMaxRootIterations);
  return best;
}

}  // namespace

IntegrationPolicy IntegrationPolicy::perSample(double t_sam_s, const model::FixedWingLimits& limits,
                                               int steps_per_sample) {
  int steps = steps_per_sample;
  // A lagged response decays as exp(-s / T) inside the sample: RK4 resolves it well with steps of at most T / 2.
  for (double tc : {limits.t_phi_s, limits.t_theta_s}) {
    if (tc > 0.0) steps = std::max(steps, static_cast<int>(std::ceil(2.0 * t_sam_s / tc)));
  }
  return {t_sam_s / steps, steps, false};
}

void IntegrationPolicy::validate(double t_sam_s) const {
  constexpr const char* kFn = "IntegrationPolicy::validate";
  requireFinite(kFn, "step_s", step_s);
  if (!(step_s > 0.0)) detail::throwPrecondition(kFn, "step_s = " + detail::str(step_s) + " must be > 0");
  if (steps_per_sample < 1) {
    detail::throwPrecondition(kFn, "steps_per_sample = " + std::to_string(steps_per_sample) + " must be >= 1");
  }
  if (std::abs(step_s * steps_per_sample - t_sam_s) > kWholeStepsTolerance * t_sam_s) {
    detail::throwPrecondition(kFn, "steps_per_sample * step_s = " + std::to_string(steps_per_sample) + " * " +
                                       detail::str(step_s) + " must equal t_sam_s = " + detail::str(t_sam_s));
  }
}

std::string IntegrationPolicy::describe() const {
  std::string s = "RK4, " + std::to_string(steps_per_sample) + (steps_per_sample == 1 ? " step" : " steps") +
                  " per t_sam";
  s += observe_steps ? ", observed at every step" : ", observed at the samples";
  return s + ", closest approach in continuous time";
}

std::uint64_t sensingSeed(std::uint64_t seed, std::size_t v) noexcept {
  return v == 0 ? seed : CounterRng(seed, static_cast<std::uint64_t>(v)).next();
}

const char* toString(PairKind k) noexcept {
  switch (k) {
    case PairKind::kEquippedEquipped: return "equipped-equipped";
    case PairKind::kEquippedScripted: return "equipped-scripted";
    case PairKind::kScriptedScripted: return "scripted-scripted";
  }
  return "?";
}

namespace {

// A neighbour found for a decision: its aircraft number and squared distance.
struct Neighbour {
  std::uint32_t index = 0;
  double d2 = 0.0;
};
// The order of "nearer": by distance, ties by aircraft number (a total order, so the nearest K are one set).
bool nearer(const Neighbour& x, const Neighbour& y) noexcept {
  return x.d2 < y.d2 || (x.d2 == y.d2 && x.index < y.index);
}

class TrafficRun;

// What equipped aircraft v's sensor asks of the others' past: scripted ones exactly, equipped ones extrapolated back
// from their current state (traffic.hpp, simplifications).
class EngineTruth final : public TruthSource {
 public:
  EngineTruth(const TrafficRun& run, std::size_t viewer) noexcept : run_(run), viewer_(viewer) {}
  void stateAt(int id, double t_s, const core::IntruderState& now, double now_t_s,
               core::IntruderState& out) const noexcept override;

 private:
  const TrafficRun& run_;
  std::size_t viewer_;
};

// Per equipped aircraft: what it decides with, sized once by the neighbours it may see.
struct Agent {
  double radius_m = 0.0;                  // neighbour radius; 0: every aircraft
  std::size_t cap = 0;                    // at most this many neighbours
  bool tell_air_velocity = false;
  std::unique_ptr<EngineTruth> truth_source;
  std::unique_ptr<Sensor> sensor;         // null: the truth is seen
  std::vector<Neighbour> near;            // capacity: its neighbour cap
  std::vector<core::IntruderState> seen;  // the neighbours' true states, in its others ids
  core::StrategyInput input;
  // Its own observers' view (only when it has observers): every other aircraft.
  std::vector<core::IntruderState> all;
  std::vector<double> distance;
  NodeView node;
};

class TrafficRun {
 public:
  TrafficRun(const Traffic& traffic, const IntegrationPolicy& policy, std::span<TrafficObserver* const> observers);
  void run();

  std::size_t equipped() const noexcept { return e_; }
  const IntruderSpec& scripted(std::size_t a) const noexcept { return traffic_.scripted[a - e_]; }
  const model::WindField* wind() const noexcept { return wind_; }
  /// Whether aircraft a exists at t: equipped ones always, scripted ones within their presence intervals (traffic
  /// that comes and goes); an absent one is neither seen nor measured, its distance +infinity.
  bool present(std::size_t a, double t) const noexcept { return a < e_ || !intermittent_ || scripted(a).presentAt(t); }

 private:
  // Whether the flight decides and moves on TBB threads (Traffic::parallel_from, Traffic::threads).
  bool onThreads() const noexcept;
  // body(i) for i in [0, count), on the flight's threads when it runs on threads.
  template <class Body>
  void forEach(std::size_t count, Body&& body);
  template <class Body>
  void forEachEquipped(Body&& body) {
    forEach(e_, std::forward<Body>(body));
  }
  Mover mover(std::size_t a) const noexcept {
    return a < e_ ? Mover{&starts_[a], nullptr} : Mover{nullptr, &scripted(a).motion};
  }
  static int othersId(std::size_t a, std::size_t viewer) noexcept {
    return static_cast<int>(a < viewer ? a : a - 1);
  }
  void snapshot(double t);
  void ownObserversBefore(std::size_t v, double t, bool first);
  void decide(std::size_t v, double t, long sample);
  void pairs(double t, bool first, double reach_m);
  bool needGrid(bool at_sample) const noexcept;
  bool scanNeighbours() const noexcept { return n_ <= kScanNeighboursUpTo; }

  const Traffic& traffic_;
  IntegrationPolicy policy_;
  std::span<TrafficObserver* const> observers_;
  std::size_t e_, n_;
  const model::WindField* wind_;
  bool intermittent_ = false;  // some scripted aircraft comes and goes
  double pair_range_m_ = 0.0;
  double max_radius_m_ = 0.0;
  std::vector<model::FixedWing> models_, starts_;  // starts_: at the last observed node, commands set
  std::vector<core::StrategyOutput> decisions_;
  std::vector<model::CommandRecord> commands_;
  std::vector<std::uint32_t> neighbour_counts_;
  std::vector<Vec3> position_, velocity_, previous_position_, previous_velocity_;
  std::vector<Agent> agents_;
  std::optional<spatial::SpatialGrid> grid_;
  std::vector<std::vector<PairView>> pair_events_;  // on threads: per chunk of kPairChunk aircraft (pairs())
#if DECONFLICT_HAVE_TBB
  std::optional<tbb::task_arena> arena_;  // Traffic::threads > 1
#endif
  double previous_t_ = 0.0;
  long sample_ = 0;
};

void EngineTruth::stateAt(int id, double t_s, const core::IntruderState& now, double now_t_s,
                          core::IntruderState& out) const noexcept {
  const std::size_t a = static_cast<std::size_t>(id) < viewer_ ? static_cast<std::size_t>(id)
                                                               : static_cast<std::size_t>(id) + 1;
  if (a >= run_.equipped()) {
    trueIntruderState(run_.scripted(a).motion, run_.wind(), t_s, out);
    return;
  }
  out.position_m = now.position_m - now.velocity_mps * (now_t_s - t_s);
  out.velocity_mps = now.velocity_mps;
}

TrafficRun::TrafficRun(const Traffic& traffic, const IntegrationPolicy& policy,
                       std::span<TrafficObserver* const> observers)
    : traffic_(traffic),
      policy_(policy),
      observers_(observers),
      e_(traffic.equipped.size()),
      n_(traffic.equipped.size() + traffic.scripted.size()),
      // Still air takes exactly the paths it always took: no wind pointer anywhere.
      wind_(traffic.wind != nullptr && !traffic.wind->calm() ? traffic.wind : nullptr) {
  constexpr const char* kFn = "sim::flyTraffic";
  if (n_ >= (std::size_t{1} << 31)) {
    detail::throwPrecondition(kFn, "aircraft = " + std::to_string(n_) + " must be < 2^31");
  }
  std::vector<const Pilot*> pilots;
  pilots.reserve(e_);
  for (std::size_t v = 0; v < e_; ++v) {
    if (traffic.equipped[v].pilot == nullptr) {
      detail::throwPrecondition(kFn, "equipped[" + std::to_string(v) + "].pilot is null");
    }
    pilots.push_back(traffic.equipped[v].pilot);
  }
  std::sort(pilots.begin(), pilots.end());
  if (std::adjacent_find(pilots.begin(), pilots.end()) != pilots.end()) {
    detail::throwPrecondition(kFn, "two equipped aircraft share one pilot: each needs its own strategy instance");
  }
  requireFinite(kFn, "conflict_range_m", traffic.conflict_range_m);
  if (!(traffic.conflict_range_m >= 0.0)) {
    detail::throwPrecondition(kFn, "conflict_range_m = " + detail::str(traffic.conflict_range_m) + " must be >= 0");
  }
  for (TrafficObserver* o : observers) pair_range_m_ = std::max(pair_range_m_, o->pairRange());
  intermittent_ = anyIntermittent(traffic.scripted);

  models_.reserve(e_);
  for (std::size_t v = 0; v < e_; ++v) {
    const EquippedAircraft& q = traffic.equipped[v];
    models_.emplace_back(q.limits, traffic.t_sam_s, q.initial);
    models_.back().setWind(wind_, traffic.t0_s);
  }
  starts_ = models_;
  decisions_.resize(e_);
  commands_.resize(e_);
  neighbour_counts_.assign(e_, 0);
  position_.resize(n_);
  velocity_.resize(n_);
  previous_position_.resize(n_);
  previous_velocity_.resize(n_);

  const std::size_t others = n_ == 0 ? 0 : n_ - 1;
  const std::size_t cap = traffic.max_neighbours == 0 ? others : std::min(traffic.max_neighbours, others);
  agents_.resize(e_);
  for (std::size_t v = 0; v < e_; ++v) {
    const EquippedAircraft& q = traffic.equipped[v];
    Agent& g = agents_[v];
    const bool sensed = q.sensing != nullptr && !q.sensing->perfect() && !q.pilot->readsTruth();
    g.radius_m = sensed && q.sensing->detection_range_m > 0.0 ? q.sensing->detection_range_m : traffic.conflict_range_m;
    max_radius_m_ = std::max(max_radius_m_, g.radius_m);
    // Perfect sensing passes the truth itself; so does a bound that reads it.
    if (sensed) {
      g.truth_source = std::make_unique<EngineTruth>(*this, v);
      g.sensor = std::make_unique<Sensor>(*q.sensing, sensingSeed(traffic.seed, v), cap, *g.truth_source,
                                          traffic.t_sam_s, traffic.t0_s);
    }
    // The airframe's own velocity differs from what the pilot is told of it under wind or a navigation error.
    g.tell_air_velocity = wind_ != nullptr || sensed;
    g.cap = cap;
    g.near.reserve(cap);
    g.seen.reserve(cap);
    if (!q.observers.empty()) {
      g.all.resize(others);
      g.distance.assign(others, 0.0);
      for (std::size_t i = 0; i < others; ++i) g.all[i].id = static_cast<int>(i);
      g.node.own = &models_[v];
      g.node.intruders = g.all;
      g.node.distance_m = g.distance;
      g.node.pilot = q.pilot;
      g.node.decision = &decisions_[v];
      g.node.command = &commands_[v];
    }
  }
  if (pair_range_m_ > 0.0 || (max_radius_m_ > 0.0 && !scanNeighbours())) grid_.emplace(n_);
  if (pair_range_m_ > 0.0 && onThreads()) {
    pair_events_.resize((n_ + kPairChunk - 1) / kPairChunk);
    for (std::vector<PairView>& events : pair_events_) events.reserve(kPairEventsPerAircraft * std::min(n_, kPairChunk));
  }
  if (traffic.threads < 0) {
    detail::throwPrecondition(kFn, "threads = " + std::to_string(traffic.threads) + " must be >= 0");
  }
#if DECONFLICT_HAVE_TBB
  if (traffic.threads > 1) arena_.emplace(traffic.threads);
#endif
  previous_t_ = traffic.t0_s;
}

bool TrafficRun::onThreads() const noexcept {
#if DECONFLICT_HAVE_TBB
  return e_ >= std::max<std::size_t>(traffic_.parallel_from, 2) && traffic_.threads != 1;
#else
  return false;
#endif
}

template <class Body>
void TrafficRun::forEach(std::size_t count, Body&& body) {
#if DECONFLICT_HAVE_TBB
  if (onThreads() && count > 1) {
    auto all = [&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t v = r.begin(); v != r.end(); ++v) body(v);
      });
    };
    if (arena_) {
      arena_->execute(all);
    } else {
      all();
    }
    return;
  }
#endif
  for (std::size_t v = 0; v < count; ++v) body(v);
}

void TrafficRun::snapshot(double t) {
  forEachEquipped([&](std::size_t v) {
    position_[v] = models_[v].state().position_m;
    velocity_[v] = models_[v].groundVelocity();
  });
  core::IntruderState b;
  for (std::size_t a = e_; a < n_; ++a) {
    trueIntruderState(scripted(a).motion, wind_, t, b);
    position_[a] = b.position_m;
    velocity_[a] = b.velocity_mps;
  }
}

bool TrafficRun::needGrid(bool at_sample) const noexcept {
  return grid_.has_value() && (pair_range_m_ > 0.0 || (at_sample && max_radius_m_ > 0.0 && !scanNeighbours()));
}

// Aircraft v's own observers: its view of every other aircraft and the closest approaches since the last node.
void TrafficRun::ownObserversBefore(std::size_t v, double t, bool first) {
  Agent& g = agents_[v];
  const Vec3& p = position_[v];
  g.node.nearest = -1;
  g.node.nearest_m = kInfinity;
  // One pass: the node's view of aircraft a, then a closest approach since the last observed node (the range rate
  // went from closing to opening). An approach's observers read none of the node's view.
  for (std::size_t a = 0, i = 0; a < n_; ++a) {
    if (a == v) continue;
    const bool here = present(a, t);
    g.all[i].position_m = position_[a];
    g.all[i].velocity_mps = velocity_[a];
    g.distance[i] = here ? (position_[a] - p).norm() : kInfinity;
    if (g.distance[i] < g.node.nearest_m) {
      g.node.nearest_m = g.distance[i];
      g.node.nearest = static_cast<int>(i);
    }
    ++i;
    if (first) continue;
    const double g0 = rangeRateTimesRange(previous_position_[v], previous_velocity_[v], previous_position_[a],
                                          previous_velocity_[a]);
    const double g1 = rangeRateTimesRange(p, velocity_[v], position_[a], velocity_[a]);
    if (!(g0 < 0.0 && g1 > 0.0)) continue;
    if (!(present(a, previous_t_) && here)) continue;  // no closest approach across an absence
    const Approach c = refineApproach(mover(v), mover(a), policy_.step_s, previous_t_, t - previous_t_, wind_, g0, g1);
    const ApproachView view{othersId(a, v), previous_t_ + c.u, c.distance_m, sample_, &decisions_[v]};
    for (Observer* o : traffic_.equipped[v].observers) o->onApproach(view);
  }
}

void TrafficRun::decide(std::size_t v, double t, long sample) {
  Agent& g = agents_[v];
  const Vec3& p = position_[v];
  const std::size_t cap = g.cap;
  g.near.clear();
  if (g.radius_m == 0.0) {
    for (std::size_t a = 0; a < n_ && g.near.size() < cap; ++a)
      if (a != v && present(a, t)) g.near.push_back({static_cast<std::uint32_t>(a), 0.0});
  } else {
    // The nearest `cap` within the radius: a max-heap on "nearer" once full (the nearest `cap` under a total order
    // are one set, whatever the order they are offered in).
    const auto offer = [&](std::uint32_t a, double d2) {
      if (a == v || cap == 0 || !present(a, t)) return;
      const Neighbour x{a, d2};
      if (g.near.size() < cap) {
        g.near.push_back(x);
        if (g.near.size() == cap) std::make_heap(g.near.begin(), g.near.end(), nearer);
      } else if (nearer(x, g.near.front())) {
        std::pop_heap(g.near.begin(), g.near.end(), nearer);
        g.near.back() = x;
        std::push_heap(g.near.begin(), g.near.end(), nearer);
      }
    };
    if (scanNeighbours()) {
      // The index's own test: |points[j] - p|^2 <= r^2.
      const double r2 = g.radius_m * g.radius_m;
      for (std::size_t a = 0; a < n_; ++a) {
        const double d2 = (position_[a] - p).squaredNorm();
        if (d2 <= r2) offer(static_cast<std::uint32_t>(a), d2);
      }
    } else {
      grid_->forEachWithin(p, g.radius_m, offer);
    }
    std::sort(g.near.begin(), g.near.end(),
              [](const Neighbour& x, const Neighbour& y) { return x.index < y.index; });
  }
  neighbour_counts_[v] = static_cast<std::uint32_t>(g.near.size());
  g.seen.clear();
  for (const Neighbour& x : g.near) {
    core::IntruderState b;
    b.position_m = position_[x.index];
    b.velocity_mps = velocity_[x.index];
    b.id = othersId(x.index, v);
    // A recorded intruder's report states the accuracy its record carried (.daa SUM columns); NaN otherwise.
    if (x.index >= e_ && !scripted(x.index).record_uncertainty.empty()) statedAccuracy(scripted(x.index), t, b);
    g.seen.push_back(b);
  }

  model::FixedWing& own = models_[v];
  const model::FixedWingState& a = own.state();
  core::StrategyInput& input = g.input;
  input = core::StrategyInput{};
  input.t_s = t;
  input.bank_rad = a.bank_rad;
  if (g.sensor) {
    input.own = g.sensor->navigation(sample, p, velocity_[v]);
    input.intruders = g.sensor->observe(t, p, g.seen);
  } else {
    input.own.position_m = p;
    input.own.velocity_mps = velocity_[v];
    input.intruders = g.seen;
  }
  if (g.tell_air_velocity) input.air_velocity_mps = a.velocity();
  decisions_[v] = traffic_.equipped[v].pilot->decide(input);
  const core::StrategyOutput& d = decisions_[v];
  commands_[v] = own.setCommand(d.heading_rad, d.elevation_rad, d.speed_mps);
}

// Every pair closer than the pair range, at this node and at a closest approach since the last one, through the
// index: a pair that came that close in the interval is within range + 2 v_max dt now. On threads, the pairs of each
// chunk of aircraft (a fixed split, the same for any thread count) are found into the chunk's own list, and the
// observers then hear them chunk by chunk: the order of one pass over a, b, which is how they hear them otherwise.
void TrafficRun::pairs(double t, bool first, double reach_m) {
  const auto pass = [&](std::size_t from, std::size_t to, auto&& emit) {
    for (std::size_t a = from; a < to; ++a) {
      if (!present(a, t)) continue;
      grid_->forEachWithin(position_[a], reach_m, [&](std::uint32_t b, double d2) {
        if (b <= a || !present(b, t)) return;
        const PairKind kind = b < e_ ? PairKind::kEquippedEquipped
                                     : (a < e_ ? PairKind::kEquippedScripted : PairKind::kScriptedScripted);
        const int ia = static_cast<int>(a), ib = static_cast<int>(b);
        if (!first) {
          const double g0 = rangeRateTimesRange(previous_position_[a], previous_velocity_[a], previous_position_[b],
                                                previous_velocity_[b]);
          const double g1 = rangeRateTimesRange(position_[a], velocity_[a], position_[b], velocity_[b]);
          if (g0 < 0.0 && g1 > 0.0 && present(a, previous_t_) && present(b, previous_t_)) {
            const Approach c =
                refineApproach(mover(a), mover(b), policy_.step_s, previous_t_, t - previous_t_, wind_, g0, g1);
            if (c.distance_m < pair_range_m_) emit(PairView{ia, ib, kind, previous_t_ + c.u, c.distance_m, true});
          }
        }
        const double d = std::sqrt(d2);
        if (d < pair_range_m_) emit(PairView{ia, ib, kind, t, d, false});
      });
    }
  };
  const auto notify = [&](const PairView& view) {
    for (TrafficObserver* o : observers_) o->onPair(view);
  };
  if (!onThreads()) {
    pass(0, n_, notify);
    return;
  }
  forEach(pair_events_.size(), [&](std::size_t chunk) {
    std::vector<PairView>& out = pair_events_[chunk];
    out.clear();
    pass(chunk * kPairChunk, std::min(n_, (chunk + 1) * kPairChunk), [&](const PairView& view) { out.push_back(view); });
  });
  for (const std::vector<PairView>& events : pair_events_)
    for (const PairView& view : events) notify(view);
}

void TrafficRun::run() {
  const double h = policy_.step_s;
  const int steps = policy_.steps_per_sample;
  const long total_steps = std::lround(traffic_.duration_s / h);
  const double t0 = traffic_.t0_s;
  TrafficNodeView view;
  view.equipped = e_;
  view.position_m = position_;
  view.velocity_mps = velocity_;
  view.models = models_;
  view.decision = decisions_;
  view.neighbours = neighbour_counts_;

  for (long s = 0; s <= total_steps; ++s) {
    const bool final = s == total_steps;
    const bool at_sample = s % steps == 0 && !final;
    if (at_sample || final || policy_.observe_steps) {
      const double t = t0 + static_cast<double>(s) * h;
      const bool first = s == 0;
      snapshot(t);
      for (std::size_t v = 0; v < e_; ++v)
        if (!traffic_.equipped[v].observers.empty()) ownObserversBefore(v, t, first);
      // A pair that came closer than the pair range since the last node is within `reach` of each other now.
      double v_max = 0.0;
      if (pair_range_m_ > 0.0)
        for (std::size_t a = 0; a < n_; ++a)
          v_max = std::max({v_max, velocity_[a].norm(), first ? 0.0 : previous_velocity_[a].norm()});
      const double reach = pair_range_m_ + 2.0 * kSpeedMargin * v_max * (first ? 0.0 : t - previous_t_);
      if (needGrid(at_sample)) {
        // One index per node, its cells wide enough for every query of the node.
        const double cell = std::max({at_sample ? max_radius_m_ : 0.0, reach, 1.0});
        if (!std::isfinite(cell)) {
          detail::throwPrecondition("sim::flyTraffic", "a ground speed is not finite at t = " + detail::str(t));
        }
        grid_->build(position_, cell);
      }
      if (at_sample) {
        sample_ = s / steps;
        forEachEquipped([&](std::size_t v) { decide(v, t, sample_); });
      }
      for (std::size_t v = 0; v < e_; ++v) {
        const std::span<Observer* const> own_observers = traffic_.equipped[v].observers;
        if (own_observers.empty()) continue;
        Agent& g = agents_[v];
        g.node.t_s = t;
        g.node.at_sample = at_sample;
        g.node.final = final;
        g.node.sample = sample_;
        if (at_sample) {
          const DecisionView d{&g.node, &g.input, g.sensor.get()};
          for (Observer* o : own_observers) o->onDecision(d);
        }
        for (Observer* o : own_observers) o->onNode(g.node);
      }
      if (pair_range_m_ > 0.0) pairs(t, first, reach);
      if (!observers_.empty()) {
        view.t_s = t;
        view.sample = sample_;
        view.at_sample = at_sample;
        view.final = final;
        for (TrafficObserver* o : observers_) o->onTrafficNode(view);
      }
      forEachEquipped([&](std::size_t v) { starts_[v] = models_[v]; });
      std::swap(position_, previous_position_);
      std::swap(velocity_, previous_velocity_);
      view.position_m = position_;  // the swap moved the buffers
      view.velocity_mps = velocity_;
      previous_t_ = t;
    }
    if (!final) {
      const double t_step = t0 + static_cast<double>(s) * h;  // never accumulated
      forEachEquipped([&](std::size_t v) {
        if (wind_ != nullptr) models_[v].setTime(t_step);
        models_[v].step(h);
        // A replayed aircraft is put back on its recorded curve after every step (the pilot still decides).
        const std::span<const TimedState> replay = traffic_.equipped[v].replay;
        if (!replay.empty()) {
          const double t_next = t0 + static_cast<double>(s + 1) * h;
          const RecordedSample r = recordedAt(replay, t_next);
          models_[v].placeOn(t_next, r.position_m, r.velocity_mps, r.headingRate());
        }
      });
    }
  }
}

}  // namespace

void flyTraffic(const Traffic& traffic, const IntegrationPolicy& policy, std::span<TrafficObserver* const> observers) {
  constexpr const char* kFn = "sim::fly";
  policy.validate(traffic.t_sam_s);
  requireFinite(kFn, "t0_s", traffic.t0_s);
  requireFinite(kFn, "duration_s", traffic.duration_s);
  requireWithin(kFn, "t0_s", kTimeBound, traffic.t0_s);
  requireWithin(kFn, "duration_s", kDurationBound, traffic.duration_s);
  // Rounded to whole steps, as Scenario::totalSteps does; the bound keeps long arithmetic and the time base exact.
  if (!(traffic.duration_s >= 0.0 && traffic.duration_s / policy.step_s < 1e12)) {
    detail::throwPrecondition(kFn, "duration_s = " + detail::str(traffic.duration_s) +
                                       " must be in [0, 1e12 steps of " + detail::str(policy.step_s) + " s]");
  }
  TrafficRun run(traffic, policy, observers);
  run.run();
}

void fly(const Flight& flight, Pilot& pilot, const IntegrationPolicy& policy,
         std::span<Observer* const> observers) {
  const EquippedAircraft own{flight.own, flight.limits, &pilot, flight.sensing, observers, flight.own_replay};
  Traffic traffic;
  traffic.equipped = {&own, 1};
  traffic.scripted = flight.intruders;
  traffic.t_sam_s = flight.t_sam_s;
  traffic.t0_s = flight.t0_s;
  traffic.duration_s = flight.duration_s;
  traffic.wind = flight.wind;
  traffic.seed = flight.seed;
  flyTraffic(traffic, policy);
}

SeparationObserver::SeparationObserver(std::size_t intruders)
    : d_min_(intruders, kInfinity), t_min_(intruders, 0.0), phase_(intruders, core::ReportedPhase::kNominal) {}

void SeparationObserver::consider(std::size_t i, double t, double d, core::ReportedPhase phase) noexcept {
  if (d < d_min_[i]) {
    d_min_[i] = d;
    t_min_[i] = t;
    phase_[i] = phase;
  }
}

void SeparationObserver::onNode(const NodeView& node) {
  for (std::size_t i = 0; i < d_min_.size(); ++i) consider(i, node.t_s, node.distance_m[i], node.decision->reported());
}

void SeparationObserver::onApproach(const ApproachView& a) {
  consider(static_cast<std::size_t>(a.intruder), a.t_s, a.distance_m, a.decision->reported());
}

int SeparationObserver::dMinIntruder() const noexcept {
  int best = -1;
  for (std::size_t i = 0; i < d_min_.size(); ++i)
    if (best < 0 || d_min_[i] < d_min_[static_cast<std::size_t>(best)]) best = static_cast<int>(i);
  return best;
}

double SeparationObserver::dMin() const noexcept {
  const int i = dMinIntruder();
  return i < 0 ? kInfinity : d_min_[static_cast<std::size_t>(i)];
}

double SeparationObserver::tDMin() const noexcept {
  const int i = dMinIntruder();
  return i < 0 ? 0.0 : t_min_[static_cast<std::size_t>(i)];
}

core::ReportedPhase SeparationObserver::phaseAtDMin() const noexcept {
  const int i = dMinIntruder();
  return i < 0 ? core::ReportedPhase::kNominal : phase_[static_cast<std::size_t>(i)];
}

}  // namespace deconflict::sim

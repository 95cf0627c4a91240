// The observers of a scenario's flight (episodes, limits, manoeuvre cost, trace) and `simulate`, which flies a
// scenario with all of them through the engine.
#include <deconflict/sim/simulate.hpp>

#include <deconflict/sim/volume_observer.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace deconflict::sim {

namespace {

// Slack on "within limits": the applied commands are clipped exactly, and the flown rates reproduce them to
// a few ulps (atan then tan, a difference of elevations over a step); 1e-9 rad or m/s is far above that and far
// below any real excess.
constexpr double kLimitTolerance = 1e-9;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool within(double x, double lo, double hi) noexcept { return x >= lo - kLimitTolerance && x <= hi + kLimitTolerance; }

// Bank of a coordinated turn flying the intruder's true horizontal turn rate (v_x a_y - v_y a_x) / v_h^2.
double coordinatedBank(const Vec3& v, const Vec3& a) noexcept {
  const double v_h = std::hypot(v.x(), v.y());
  if (v_h == 0.0) return 0.0;
  return std::atan((v.x() * a.y() - v.y() * a.x()) / (v_h * kGravity));
}

}  // namespace

// ---- episodes ---------------------------------------------------------------------------------------------------

void EpisodeObserver::distance(double t_s, double d_m) noexcept {
  last_d_ = d_m;
  last_t_ = t_s;
  if (d_m < window_d_) {
    window_d_ = d_m;
    window_t_ = t_s;
  }
}

void EpisodeObserver::closeWindow(Episode& e) const noexcept {
  e.d_min_m = window_d_;
  e.t_d_min_s = window_t_;
}

void EpisodeObserver::onApproach(const ApproachView& a) {
  if (a.distance_m < window_d_) {
    window_d_ = a.distance_m;
    window_t_ = a.t_s;
  }
}

void EpisodeObserver::onDecision(const DecisionView& d) {
  // The sample's distance belongs to the window the decision may close.
  distance(d.node->t_s, d.node->nearest_m);
  const core::StrategyOutput& out = *d.node->decision;
  const double t_s = d.node->t_s;
  const core::Phase p = out.phase;
  if (!open_ && p == core::Phase::kAvoiding) {
    Episode e;
    e.start_s = t_s;
    episodes_.push_back(e);
    open_ = true;
  }
  if (open_) {
    Episode& e = episodes_.back();
    switch (p) {
      case core::Phase::kAvoiding:
        // Avoidance interrupting a recovery makes that recovery void: the recovery start reported is the
        // last one before the end of the episode.
        if (previous_ == core::Phase::kRecovering) e.recovery_start_s = -1.0;
        // ES's holding is part of the episode's avoidance time but takes no avoidance decision: not counted.
        if (out.reported() == core::ReportedPhase::kHolding) break;
        ++e.mode_counts[static_cast<std::size_t>(out.mode)];
        if (out.status == core::Status::kInfeasible) ++e.infeasible_samples;
        if (out.status == core::Status::kInside) ++e.inside_samples;
        break;
      case core::Phase::kRecovering:
        if (previous_ != core::Phase::kRecovering) e.recovery_start_s = t_s;
        break;
      case core::Phase::kNominal:
        // A strategy without a recovery phase (a baseline) goes straight back: zero-length recovery.
        if (e.recovery_start_s < 0.0) e.recovery_start_s = t_s;
        e.end_s = t_s;
        closeWindow(e);
        open_ = false;
        // The next window starts at this sample.
        window_d_ = last_d_;
        window_t_ = last_t_;
        break;
    }
  }
  previous_ = p;
}

void EpisodeObserver::onNode(const NodeView& node) {
  // A sample's distance was taken by onDecision, before the decision.
  if (!node.at_sample) distance(node.t_s, node.nearest_m);
  if (node.final && open_) closeWindow(episodes_.back());
}

// ---- limits -----------------------------------------------------------------------------------------------------

LimitsObserver::LimitsObserver(RunMetrics& metrics, const model::FixedWingLimits& limits, double initial_speed_mps,
                               double initial_elevation_rad)
    : m_(metrics), limits_(limits), previous_elevation_rad_(initial_elevation_rad) {
  m_.speed_min_mps = initial_speed_mps;
  m_.speed_max_mps = initial_speed_mps;
}

void LimitsObserver::onDecision(const DecisionView& d) {
  const model::CommandRecord& c = *d.node->command;
  const model::FixedWingLimits& lim = limits_;
  ++m_.decisions;
  m_.bank_requested_max_rad = std::max(m_.bank_requested_max_rad, std::abs(c.bank_requested_rad));
  m_.bank_applied_max_rad = std::max(m_.bank_applied_max_rad, std::abs(c.bank_applied_rad));
  m_.elevation_requested_max_rad = std::max(m_.elevation_requested_max_rad, std::abs(c.elevation_requested_rad));
  m_.elevation_applied_max_rad = std::max(m_.elevation_applied_max_rad, std::abs(c.elevation_applied_rad));
  m_.turn_rate_requested_max_rad_s = std::max(m_.turn_rate_requested_max_rad_s, std::abs(c.turn_rate_requested_rad_s));
  m_.turn_rate_applied_max_rad_s = std::max(m_.turn_rate_applied_max_rad_s, std::abs(c.turn_rate_applied_rad_s));
  m_.commands_within_limits = m_.commands_within_limits &&
                              within(c.bank_applied_rad, -lim.bank_max_rad, lim.bank_max_rad) &&
                              within(c.turn_rate_applied_rad_s, -lim.turn_rate_max_rad_s, lim.turn_rate_max_rad_s) &&
                              within(c.elevation_applied_rad, -lim.dive_max_rad, lim.climb_max_rad) &&
                              within(c.speed_applied_mps, lim.speed_min_mps, lim.speed_max_mps);
}

void LimitsObserver::onNode(const NodeView& node) {
  const model::FixedWingLimits& lim = limits_;
  const model::FixedWingState& a = node.own->state();
  const double turn_rate = node.own->turnRate();
  m_.turn_rate_flown_max_rad_s = std::max(m_.turn_rate_flown_max_rad_s, std::abs(turn_rate));
  m_.speed_min_mps = std::min(m_.speed_min_mps, a.speed_mps);
  m_.speed_max_mps = std::max(m_.speed_max_mps, a.speed_mps);
  const double elevation_rate = first_ ? 0.0 : (a.elevation_rad - previous_elevation_rad_) / (node.t_s - previous_t_);
  first_ = false;
  previous_elevation_rad_ = a.elevation_rad;
  previous_t_ = node.t_s;
  m_.commands_within_limits = m_.commands_within_limits &&
                              within(turn_rate, -lim.turn_rate_max_rad_s, lim.turn_rate_max_rad_s) &&
                              within(a.bank_rad, -lim.bank_max_rad, lim.bank_max_rad) &&
                              within(elevation_rate, -lim.elevation_rate_max_rad_s, lim.elevation_rate_max_rad_s) &&
                              within(a.speed_mps, lim.speed_min_mps, lim.speed_max_mps);
}

// ---- manoeuvre cost ---------------------------------------------------------------------------------------------

void CostObserver::onDecision(const DecisionView& d) {
  const core::StrategyOutput& out = *d.node->decision;
  const model::CommandRecord& c = *d.node->command;
  const double t = d.node->t_s;
  if (cost_.first_alert_s < 0.0 && (out.conflict || out.phase != core::Phase::kNominal)) cost_.first_alert_s = t;
  // As in the episodes: ES's holding samples take no avoidance decision.
  if (out.reported() == core::ReportedPhase::kAvoiding) {
    ++cost_.mode_counts[static_cast<std::size_t>(out.mode)];
    if (out.status == core::Status::kInfeasible) ++cost_.infeasible_samples;
    if (out.status == core::Status::kInside) ++cost_.inside_samples;
  }
  if (out.phase != core::Phase::kNominal) cost_.time_off_plan_s += t_sam_s_;
  cost_.turn_effort_deg += radToDeg(std::abs(c.turn_rate_applied_rad_s - plan_.headingRate()) * t_sam_s_);
  cost_.elevation_effort_deg_s += radToDeg(std::abs(c.elevation_applied_rad - plan_.elevationAt(t)) * t_sam_s_);
}

void CostObserver::onNode(const NodeView& node) {
  const Vec3& p = node.own->state().position_m;
  cost_.max_path_deviation_m =
      std::max(cost_.max_path_deviation_m, (p - node.pilot->plannedPositionAt(node.t_s)).norm());
  // Warm-started from the last node's abeam time: exact for a line, one Newton iteration for a helix at run's 10-ms
  // nodes (a few at the sweep's 1-s nodes); up to eight where the ownship is nearly a turn radius inside the turn,
  // where "the nearest point of the path" stops being one point.
  abeam_t_s_ = plan_.abeamTime(p, first_node_ ? node.t_s : abeam_t_s_ + (node.t_s - last_node_t_s_), 8);
  last_node_t_s_ = node.t_s;
  first_node_ = false;
  cost_.max_plan_offset_m = std::max(cost_.max_plan_offset_m, (p - plan_.positionAt(abeam_t_s_)).norm());
  if (node.final) {
    // Along-track lag behind the original (not re-timed) plan at the end.
    const core::PlanSample end = plan_.at(node.t_s);
    cost_.extra_distance_m = (end.position_m - p).dot(end.velocity_mps.normalized());
  }
}

// ---- trace ------------------------------------------------------------------------------------------------------

void TraceObserver::onNode(const NodeView& node) {
  const model::FixedWingState& a = node.own->state();
  const core::StrategyOutput& last = *node.decision;
  TraceRow row;
  row.t_s = node.t_s;
  row.uav = 0;
  row.position_m = a.position_m;
  row.velocity_mps = node.own->groundVelocity();
  row.heading_rad = a.heading_rad;
  row.elevation_rad = a.elevation_rad;
  row.bank_rad = a.bank_rad;
  // +infinity when no intruder is there (all absent): an empty field rather than "inf".
  row.distance_m = std::isfinite(node.nearest_m) ? node.nearest_m : std::numeric_limits<double>::quiet_NaN();
  row.phase = last.reported();
  row.stage = last.es.stage;
  row.mode = last.mode;
  row.status = last.status;
  row.command = *node.command;
  row.planned_position_m = node.pilot->plannedPositionAt(node.t_s);
  row.alert_level = alerts_ ? alerts_->level() : 0;
  sink_.write(row);
  for (std::size_t i = 0; i < node.intruders.size(); ++i) {
    TraceRow b;
    b.t_s = node.t_s;
    b.uav = static_cast<int>(i) + 1;
    b.alert_level = alerts_ ? alerts_->intruderLevel(i) : 0;
    if (!std::isfinite(node.distance_m[i])) {
      // Absent at this time (traffic that comes and goes): a row of empty fields, so that every UAV keeps a row at
      // every time and nothing is drawn or exported there.
      constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
      b.position_m = b.velocity_mps = b.planned_position_m = Vec3::Constant(kNaN);
      b.heading_rad = b.elevation_rad = b.bank_rad = b.distance_m = kNaN;
      sink_.write(b);
      continue;
    }
    b.position_m = node.intruders[i].position_m;
    b.velocity_mps = node.intruders[i].velocity_mps;
    b.heading_rad = headingOf(b.velocity_mps);
    b.elevation_rad = elevationOf(b.velocity_mps);
    b.bank_rad = coordinatedBank(b.velocity_mps, intruders_[i].motion.accelerationAt(node.t_s));
    b.distance_m = node.distance_m[i];
    b.planned_position_m = Vec3::Zero();
    sink_.write(b);
  }
}

void TraceObserver::onDecision(const DecisionView& d) {
  if (d.sensor == nullptr) return;
  const double t = d.node->t_s;
  ReportRow own;
  own.t_s = t;
  own.uav = 0;
  own.seen = true;
  own.position_m = d.input->own.position_m;
  own.velocity_mps = d.input->own.velocity_mps;
  own.report_time_s = t;
  sink_.writeReport(own);
  for (std::size_t i = 0; i < d.sensor->size(); ++i) {
    ReportRow r;
    r.t_s = t;
    r.uav = static_cast<int>(i) + 1;
    r.seen = d.sensor->seen(i);
    if (r.seen) {
      const core::IntruderState& b = d.sensor->report(i);
      r.position_m = b.position_m;
      r.velocity_mps = b.velocity_mps;
      r.report_time_s = b.time_s;
    }
    sink_.writeReport(r);
  }
}

// ---- simulate ---------------------------------------------------------------------------------------------------

RunResult simulate(const Scenario& scenario, Pilot& pilot, TraceSink* sink) {
  scenario.validate();
  return simulate(scenario, pilot, sink, scenario.fixedStepPolicy());
}

RunResult simulate(const Scenario& scenario, Pilot& pilot, TraceSink* sink, const IntegrationPolicy& policy,
                   std::span<Observer* const> extra) {
  scenario.validate();
  return simulate(scenario, pilot, sink, policy, scenario.windField(), extra);
}

OwnshipObservers::OwnshipObservers(const Scenario& scenario, const Flight& flight, RunMetrics& metrics)
    : metrics_(metrics),
      r_safe_m_(scenario.guidance.avoidance.r_safe_m),
      intruders_(scenario.intruders.size()),
      separation_(scenario.intruders.size()),
      episodes_(metrics.episodes),
      limits_(metrics, scenario.limits, flight.own.speed_mps, flight.own.elevation_rad),
      cost_(metrics.cost, scenario.ownship.plan(), scenario.t_sam_s),
      alerts_(scenario.alerting, scenario.intruders.size()),
      volume_(scenario.separationVolume()),
      volumes_(volume_, scenario.nmac, scenario.intruders.size()),
      list_{&separation_, &episodes_, &limits_, &cost_, &alerts_, &volumes_},
      observers_(volume_.kind == core::VolumeKind::kSphere ? 5 : 6) {}

void OwnshipObservers::finish() {
  RunMetrics& m = metrics_;
  const std::size_t n = intruders_;
  m.first_alert_level_s = alerts_.firstAtLevel();
  m.d_min_m = separation_.dMin();
  m.t_d_min_s = separation_.tDMin();
  m.d_min_intruder = separation_.dMinIntruder();
  m.phase_at_d_min = separation_.phaseAtDMin();
  const bool sphere = volume_.kind == core::VolumeKind::kSphere;
  m.volume = volume_.kind;
  // The sphere's figures are d_min's (continuous, refined at the closest approach), so its bytes stay.
  m.well_clear_ratio = sphere ? m.d_min_m / r_safe_m_ : volumes_.ratio();
  m.t_well_clear_ratio_s = sphere ? m.t_d_min_s : volumes_.tRatio();
  m.loss_of_separation = sphere ? separation_.lossOfSeparation(r_safe_m_) : volumes_.ratio() < 1.0;
  m.nmac_ratio = sphere ? std::numeric_limits<double>::infinity() : volumes_.nmacRatio();  // not measured: unused
  m.nmac = m.nmac_ratio < 1.0;
  m.intruder_d_min_m.resize(n);
  m.intruder_t_d_min_s.resize(n);
  m.intruder_well_clear_ratio.resize(n);
  m.intruder_loss.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    m.intruder_d_min_m[i] = separation_.intruderDMin(i);
    m.intruder_t_d_min_s[i] = separation_.intruderTDMin(i);
    m.intruder_well_clear_ratio[i] = sphere ? m.intruder_d_min_m[i] / r_safe_m_ : volumes_.intruderRatio(i);
    m.intruder_loss[i] = sphere ? m.intruder_d_min_m[i] < r_safe_m_ : volumes_.intruderRatio(i) < 1.0;
  }
}

RunResult simulate(const Scenario& scenario, Pilot& pilot, TraceSink* sink, const IntegrationPolicy& policy,
                   const model::WindField& wind, std::span<Observer* const> extra) {
  scenario.validate();
  const Flight flight = scenario.flight(&wind);

  RunResult result;
  result.integration = policy.describe();
  OwnshipObservers measured(scenario, flight, result.metrics);
  std::vector<Observer*> observers(measured.list().begin(), measured.list().end());
  std::optional<TraceObserver> trace;
  if (sink != nullptr) observers.push_back(&trace.emplace(*sink, scenario.intruders, &measured.alerts()));
  observers.insert(observers.end(), extra.begin(), extra.end());

  fly(flight, pilot, policy, observers);
  measured.finish();
  return result;
}

}  // namespace deconflict::sim

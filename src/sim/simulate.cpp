#include <deconflict/sim.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace deconflict::sim {

namespace {

// Slack on "within limits": the applied commands are clipped exactly, and the flown rates reproduce them to
// a few ulps (atan then tan, a difference of elevations over dt); 1e-9 rad or m/s is far above that and far
// below any real excess.
constexpr double kLimitTolerance = 1e-9;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Episodes from the strategy's phase telemetry (one call per decision sample) and the distances of every dt
// sample. An episode opens at an avoidance sample, and closes at the first nominal sample after it.
// Its d_min covers the window from the previous episode's end (or t = 0) to its own end (or the run's end).
class EpisodeTracker {
 public:
  explicit EpisodeTracker(std::vector<Episode>& episodes) : episodes_(episodes) {}

  void distance(double t_s, double d_m) noexcept {
    last_d_ = d_m;
    last_t_ = t_s;
    if (d_m < window_d_) {
      window_d_ = d_m;
      window_t_ = t_s;
    }
  }

  void decision(double t_s, const core::StrategyOutput& out) {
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
          ++e.mode_counts[static_cast<std::size_t>(out.mode)];
          if (out.status == core::Status::kInfeasible) ++e.infeasible_samples;
          if (out.status == core::Status::kInside) ++e.inside_samples;
          break;
        case core::Phase::kHolding:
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

  void finish() {
    if (open_) closeWindow(episodes_.back());
  }

 private:
  void closeWindow(Episode& e) const noexcept {
    e.d_min_m = window_d_;
    e.t_d_min_s = window_t_;
  }

  std::vector<Episode>& episodes_;
  bool open_ = false;
  core::Phase previous_ = core::Phase::kNominal;
  double window_d_ = kInfinity;
  double window_t_ = 0.0;
  double last_d_ = kInfinity;
  double last_t_ = 0.0;
};

// Bank of a coordinated turn flying the intruder's true horizontal turn rate (v_x a_y - v_y a_x) / v_h^2.
double coordinatedBank(const Vec3& v, const Vec3& a) noexcept {
  const double v_h = std::hypot(v.x(), v.y());
  if (v_h == 0.0) return 0.0;
  return std::atan((v.x() * a.y() - v.y() * a.x()) / (v_h * kGravity));
}

bool within(double x, double lo, double hi) noexcept { return x >= lo - kLimitTolerance && x <= hi + kLimitTolerance; }

}  // namespace

RunResult simulate(const Scenario& scenario, core::Strategy& strategy, TraceSink* sink) {
  scenario.validate();
  const int steps_per_sample = scenario.stepsPerSample();
  const long total_steps = scenario.totalSteps();
  const double dt = scenario.dt_s;
  const model::FixedWingLimits& lim = scenario.limits;
  const std::size_t n = scenario.intruders.size();

  model::FixedWingState initial;
  initial.position_m = scenario.ownship.position_m;
  initial.speed_mps = scenario.ownship.velocity_mps.norm();
  initial.heading_rad = headingOf(scenario.ownship.velocity_mps);
  initial.elevation_rad = elevationOf(scenario.ownship.velocity_mps);
  initial.bank_rad = 0.0;
  model::FixedWing own(lim, scenario.t_sam_s, initial);

  // Every buffer the loop touches, sized once.
  std::vector<core::IntruderState> snapshot(n);
  std::vector<double> distance(n, 0.0);
  const std::span<const core::IntruderState> snapshot_view(snapshot.data(), n);

  RunResult result;
  result.strategy = std::string(strategy.name());
  RunMetrics& m = result.metrics;
  m.d_min_m = kInfinity;  // the minimum over no intruders
  m.speed_min_mps = initial.speed_mps;
  m.speed_max_mps = initial.speed_mps;
  EpisodeTracker episodes(m.episodes);

  core::StrategyOutput last;
  model::CommandRecord command;
  double previous_elevation = initial.elevation_rad;

  for (long k = 0; k <= total_steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const model::FixedWingState& a = own.state();

    // The world at this dt sample: true intruder states and distances.
    double nearest = kInfinity;
    int nearest_index = -1;
    for (std::size_t i = 0; i < n; ++i) {
      scenario.intruders[i].motion.stateAt(t, snapshot[i].position_m, snapshot[i].velocity_mps);
      distance[i] = (snapshot[i].position_m - a.position_m).norm();
      if (distance[i] < nearest) {
        nearest = distance[i];
        nearest_index = static_cast<int>(i);
      }
    }
    if (nearest < m.d_min_m) {
      m.d_min_m = nearest;
      m.t_d_min_s = t;
      m.d_min_intruder = nearest_index;
    }
    episodes.distance(t, nearest);

    // Phase one of a sample: decide from the snapshot. Phase two: move (the steps below, to the next sample).
    if (k % steps_per_sample == 0 && k < total_steps) {
      core::StrategyInput input;
      input.t_s = t;
      input.own.position_m = a.position_m;
      input.own.velocity_mps = a.velocity();
      input.bank_rad = a.bank_rad;
      input.intruders = snapshot_view;
      last = strategy.decide(input);
      command = own.setCommand(last.heading_rad, last.elevation_rad, last.speed_mps);
      ++m.decisions;

      m.bank_requested_max_rad = std::max(m.bank_requested_max_rad, std::abs(command.bank_requested_rad));
      m.bank_applied_max_rad = std::max(m.bank_applied_max_rad, std::abs(command.bank_applied_rad));
      m.elevation_requested_max_rad =
          std::max(m.elevation_requested_max_rad, std::abs(command.elevation_requested_rad));
      m.elevation_applied_max_rad = std::max(m.elevation_applied_max_rad, std::abs(command.elevation_applied_rad));
      m.turn_rate_requested_max_rad_s =
          std::max(m.turn_rate_requested_max_rad_s, std::abs(command.turn_rate_requested_rad_s));
      m.turn_rate_applied_max_rad_s = std::max(m.turn_rate_applied_max_rad_s, std::abs(command.turn_rate_applied_rad_s));
      m.commands_within_limits =
          m.commands_within_limits &&
          within(command.bank_applied_rad, -lim.bank_max_rad, lim.bank_max_rad) &&
          within(command.turn_rate_applied_rad_s, -lim.turn_rate_max_rad_s, lim.turn_rate_max_rad_s) &&
          within(command.elevation_applied_rad, -lim.dive_max_rad, lim.climb_max_rad) &&
          within(command.speed_applied_mps, lim.speed_min_mps, lim.speed_max_mps);
      episodes.decision(t, last);
    }

    // What is flown, every dt.
    const double turn_rate = own.turnRate();
    m.turn_rate_flown_max_rad_s = std::max(m.turn_rate_flown_max_rad_s, std::abs(turn_rate));
    m.speed_min_mps = std::min(m.speed_min_mps, a.speed_mps);
    m.speed_max_mps = std::max(m.speed_max_mps, a.speed_mps);
    const double elevation_rate = k == 0 ? 0.0 : (a.elevation_rad - previous_elevation) / dt;
    previous_elevation = a.elevation_rad;
    m.commands_within_limits = m.commands_within_limits &&
                               within(turn_rate, -lim.turn_rate_max_rad_s, lim.turn_rate_max_rad_s) &&
                               within(a.bank_rad, -lim.bank_max_rad, lim.bank_max_rad) &&
                               within(elevation_rate, -lim.elevation_rate_max_rad_s, lim.elevation_rate_max_rad_s) &&
                               within(a.speed_mps, lim.speed_min_mps, lim.speed_max_mps);
    const Vec3 planned = strategy.plannedAt(t).position_m;
    m.max_path_deviation_m = std::max(m.max_path_deviation_m, (a.position_m - planned).norm());

    if (sink != nullptr) {
      TraceRow row;
      row.t_s = t;
      row.uav = 0;
      row.position_m = a.position_m;
      row.velocity_mps = a.velocity();
      row.heading_rad = a.heading_rad;
      row.elevation_rad = a.elevation_rad;
      row.bank_rad = a.bank_rad;
      row.distance_m = nearest;
      row.phase = last.phase;
      row.stage = last.stage;
      row.mode = last.mode;
      row.status = last.status;
      row.command = command;
      row.planned_position_m = planned;
      sink->write(row);
      for (std::size_t i = 0; i < n; ++i) {
        TraceRow b;
        b.t_s = t;
        b.uav = static_cast<int>(i) + 1;
        b.position_m = snapshot[i].position_m;
        b.velocity_mps = snapshot[i].velocity_mps;
        b.heading_rad = headingOf(b.velocity_mps);
        b.elevation_rad = elevationOf(b.velocity_mps);
        b.bank_rad = coordinatedBank(b.velocity_mps, scenario.intruders[i].motion.accelerationAt(t));
        b.distance_m = distance[i];
        b.planned_position_m = Vec3::Zero();
        sink->write(b);
      }
    }

    if (k < total_steps) own.step(dt);
  }

  episodes.finish();
  m.loss_of_separation = m.d_min_m < scenario.guidance.avoidance.r_safe_m;
  return result;
}

}  // namespace deconflict::sim

#pragma once
/// @file track_log.hpp
/// What es-robust believed about each intruder, beside the truth, for the report (docs/robust.md section 9): at every
/// decision, each track's estimated turn rate and acceleration against the intruder's true ones, and the tube it
/// predicted for the intruder's closest approach against where the intruder really was then.
///
/// The truth comes from the flight (the engine's true states at the observed nodes; the true acceleration is the
/// central difference of the true velocities about the decision's node), so it holds whatever moves the intruders.
/// The closest approach of an intruder is its continuous-time minimum (SeparationObserver); the tube is compared at
/// the observed node nearest it, where the truth is exact, not interpolated.

#include <deconflict/robust/tracker.hpp>
#include <deconflict/sim/engine.hpp>
#include <deconflict/strategies/es_robust.hpp>

#include <string>
#include <vector>

namespace deconflict::eval {

/// One intruder's log, one entry per decision at which es-robust had a track of it (columns in SI).
struct IntruderTrackLog {
  int intruder = -1;                       ///< index in the scenario
  std::vector<double> t_s;                 ///< decision time
  std::vector<int> reports;                ///< reports in the fit
  std::vector<double> weight_cv, weight_ct, weight_ca;
  std::vector<double> turn_rate_est_rad_s, turn_rate_true_rad_s;    ///< CT's estimate; true (v_x a_y - v_y a_x) / v_h^2
  std::vector<double> acceleration_est_mps2, acceleration_true_mps2;  ///< |CA's acceleration|; |true acceleration|
  /// At the closest approach (NaN for decisions at or after it): look-ahead from the time the estimate describes,
  /// the distance from the most plausible model's predicted position to the true one, that model's tube radius, and
  /// whether some model in the planner's set (weight >= model_weight_min) held the truth inside its tube.
  std::vector<double> lookahead_s, cpa_error_m, cpa_tube_radius_m;
  std::vector<int> cpa_inside;             ///< 1, 0, or -1 where not predicted
  double t_cpa_s = 0.0;                    ///< the intruder's continuous-time closest approach
};

/// Records es-robust's tracks at every decision of a flight; any other pilot leaves it empty. Not a hot-path
/// observer: it keeps the true intruder positions at every node (for the closest approach), for `run`, not `sweep`.
class TrackLogObserver final : public sim::Observer {
 public:
  explicit TrackLogObserver(std::size_t intruders) : intruders_(intruders) {}
  void onDecision(const sim::DecisionView& d) override;
  void onNode(const sim::NodeView& node) override;

  /// The logs, closest-approach columns filled from each intruder's t_d_min (RunMetrics::intruder_t_d_min_s).
  /// Empty when the pilot was not es-robust.
  std::vector<IntruderTrackLog> finish(const std::vector<double>& t_d_min_s) const;

 private:
  struct Entry {
    std::size_t node;            // index into node_t_ of the decision's node
    int intruder;
    robust::MotionEstimate estimate;
  };
  std::size_t intruders_;
  bool active_ = true;  // false from the first decision on when the pilot is not es-robust
  const strategies::EsRobustStrategy* strategy_ = nullptr;
  robust::TubeParams tube_;
  double weight_min_ = 0.0;
  std::vector<Entry> entries_;
  std::vector<double> node_t_;
  std::vector<Vec3> node_p_, node_v_;  // true intruder states, node-major
};

}  // namespace deconflict::eval

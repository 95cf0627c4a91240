// es-robust's tracks against the truth, decision by decision (eval/track_log.hpp).
#include <deconflict/eval/track_log.hpp>

#include <deconflict/robust/planner.hpp>
#include <deconflict/robust/prediction.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace deconflict::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void TrackLogObserver::onDecision(const sim::DecisionView& d) {
  if (!active_) return;
  if (strategy_ == nullptr) {
    strategy_ = dynamic_cast<const strategies::EsRobustStrategy*>(d.node->pilot);
    active_ = strategy_ != nullptr;
    if (!active_) return;
    tube_ = strategy_->params().tube;
    weight_min_ = strategy_->planner().params().model_weight_min;
  }
  // The decision's node is the one onNode records next (the engine reports a decision before its node).
  const std::size_t node = node_t_.size();
  for (const robust::MotionEstimate& e : strategy_->tracker().estimates()) {
    if (e.id >= 0 && static_cast<std::size_t>(e.id) < intruders_) entries_.push_back({node, e.id, e});
  }
}

void TrackLogObserver::onNode(const sim::NodeView& node) {
  if (!active_) return;
  node_t_.push_back(node.t_s);
  for (const core::IntruderState& b : node.intruders) {
    node_p_.push_back(b.position_m);
    node_v_.push_back(b.velocity_mps);
  }
}

std::vector<IntruderTrackLog> TrackLogObserver::finish(const std::vector<double>& t_d_min_s) const {
  std::vector<IntruderTrackLog> logs;
  if (strategy_ == nullptr || node_t_.empty()) return logs;
  const std::size_t n = intruders_, nodes = node_t_.size();
  logs.resize(n);
  std::vector<std::size_t> cpa_node(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    logs[i].intruder = static_cast<int>(i);
    logs[i].t_cpa_s = i < t_d_min_s.size() ? t_d_min_s[i] : kNaN;
    const auto it = std::lower_bound(node_t_.begin(), node_t_.end(), logs[i].t_cpa_s);
    std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - node_t_.begin()), nodes - 1);
    if (k > 0 && std::abs(node_t_[k - 1] - logs[i].t_cpa_s) <= std::abs(node_t_[k] - logs[i].t_cpa_s)) --k;
    cpa_node[i] = k;
  }
  for (const Entry& en : entries_) {
    if (en.node >= nodes) continue;  // a decision after the last node (cannot happen; kept total)
    const auto i = static_cast<std::size_t>(en.intruder);
    IntruderTrackLog& log = logs[i];
    const robust::MotionEstimate& e = en.estimate;
    const Vec3& v = node_v_[en.node * n + i];
    // Central difference of the true velocity about the decision's node (one-sided at the ends).
    const std::size_t lo = en.node > 0 ? en.node - 1 : en.node, hi = en.node + 1 < nodes ? en.node + 1 : en.node;
    const double dt = node_t_[hi] - node_t_[lo];
    const Vec3 a = dt > 0.0 ? Vec3((node_v_[hi * n + i] - node_v_[lo * n + i]) / dt) : Vec3(Vec3::Zero());
    log.t_s.push_back(node_t_[en.node]);
    log.reports.push_back(e.reports);
    log.weight_cv.push_back(e.weight[0]);
    log.weight_ct.push_back(e.weight[1]);
    log.weight_ca.push_back(e.weight[2]);
    log.turn_rate_est_rad_s.push_back(e.turn_rate_rad_s);
    log.turn_rate_true_rad_s.push_back(headingRate(v, a));
    log.acceleration_est_mps2.push_back(e.acceleration_mps2.norm());
    log.acceleration_true_mps2.push_back(a.norm());
    const std::size_t k = cpa_node[i];
    const double s = node_t_[k] - (e.t_s + e.age_s);  // from the time the state describes (the decision)
    if (!(node_t_[k] > node_t_[en.node]) || !(s >= 0.0)) {
      log.lookahead_s.push_back(kNaN);
      log.cpa_error_m.push_back(kNaN);
      log.cpa_tube_radius_m.push_back(kNaN);
      log.cpa_inside.push_back(-1);
      continue;
    }
    const Vec3& truth = node_p_[k * n + i];
    const auto best = static_cast<std::size_t>(std::max_element(e.weight.begin(), e.weight.end()) - e.weight.begin());
    double best_error = kNaN, best_radius = kNaN;
    bool inside = false;
    // The planner's set and each member's tube, by the planner's own rule.
    robust::TubeParams tube = tube_;
    robust::MotionEstimate adjusted;
    const robust::MotionEstimate& member = robust::memberTube(e, tube, adjusted, strategy_->planner().predictor().limits());
    for (std::size_t m = 0; m < robust::kMotionModels; ++m) {
      const auto model = static_cast<robust::MotionModel>(m);
      if (m != best && !robust::inPredictionSet(e, model, weight_min_)) continue;
      Vec3 p, pv;
      robust::predictState(member, model, s, p, pv);
      const double error = (p - truth).norm(), radius = robust::tubeRadius(tube, member, model, s).r_m;
      inside = inside || error <= radius;
      if (m == best) {
        best_error = error;
        best_radius = radius;
      }
    }
    log.lookahead_s.push_back(s);
    log.cpa_error_m.push_back(best_error);
    log.cpa_tube_radius_m.push_back(best_radius);
    log.cpa_inside.push_back(inside ? 1 : 0);
  }
  return logs;
}

}  // namespace deconflict::eval

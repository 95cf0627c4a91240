#pragma once
/// @file planner.hpp
/// The decision of es-robust (docs/robust.md section 4): among commands the ownship holds (turn at the limit to a
/// heading, climb or dive to an elevation, speed within limits, then hold), the smallest change from the command it
/// would fly without intruders (the plan-tracking law's) whose predicted
/// path keeps every intruder model's tube at or beyond A_t over the horizon, in Table 1's order: heading on the
/// locked side, then elevation, then both, then speed; with none clear, the command with the largest worst-case
/// clearance (status infeasible). A chosen command is resolved to the boundary: its margin (clearance - A_t) is 0
/// to kBoundaryToleranceM, on the clear side, whenever a change was needed.
///
/// Allocation: buffers are sized at construction (max intruders x models, horizon nodes); decide allocates nothing.
/// The look-ahead can be shortened per decision (setHorizon) within those buffers. The predictions of a decision
/// (PlannerWorkspace) live in the planner, or with Workspace::kThread in one workspace per thread that every such
/// planner of the thread shares: nothing in them is read across decisions (predict() rebuilds them all), so a swarm
/// keeps one set per thread instead of one per aircraft (docs/swarm.md section 6.5).

#include <deconflict/core/avoidance.hpp>
#include <deconflict/core/roots.hpp>
#include <deconflict/core/well_clear.hpp>
#include <deconflict/robust/prediction.hpp>

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace deconflict::robust {

/// The margin of an exact boundary is in [0, kBoundaryToleranceM] (the 1e-6 m, with room for round-off).
inline constexpr double kBoundaryToleranceM = 1e-7;

struct PlannerParams {
  double horizon_s = 60.0;                    ///< look-ahead of conflict detection and of every candidate
  double model_weight_min = 0.05;             ///< intruder models with less plausibility are left out of the set
  double heading_step_rad = degToRad(5.0);    ///< scan step of the heading search
  double elevation_step_rad = degToRad(2.0);  ///< scan step of the elevation search
  double combined_elevation_weight = 1.5;     ///< cost |d heading| + this |d elevation| among combined commands
  /// Spacing of the predicted paths' nodes, a whole multiple of t_sam: the ownship is flown in the head a sample at
  /// a time, the clearance is taken on the Hermite curve through these nodes. One sample: a held command changes
  /// its turn rate at sample times, and a node spacing of two samples put the Hermite curve decimetres off such a
  /// path, enough to end a boundary resolution just inside A_t when c_r is 0.
  double node_spacing_s = 1.0;
  /// The searches of a decision evaluate at most this many predicted paths (a bound on its cost for real time):
  /// the search in Table 1's order stops there, and with nothing clear found the best effort follows (its grid
  /// has its own fixed size).
  int max_evaluations = 150;
  /// Throws PreconditionError naming the field, its value and the rule.
  void validate() const;
};

/// What a search found.
struct PlanResult {
  HoldCommand command;
  core::Mode mode = core::Mode::kNone;
  core::Status status = core::Status::kOk;
  double margin_m = 0.0;   ///< clearance - A_t of the command's predicted path (worst over the set)
  int side_horizontal = 0;  ///< +1 left, -1 right, 0 unused
  int side_vertical = 0;    ///< +1 up, -1 down, 0 unused
  bool speed_changed = false;
  bool at_reference = false;  ///< the reference command itself is clear (the command is the reference)
  int evaluations = 0;      ///< predicted paths evaluated
  /// |d margin / d parameter| at the resolved boundary of a heading or elevation command (the secant of the last
  /// bracket; per radian), 0 when none was resolved: the next decision's first guess of where the boundary moved.
  double boundary_slope = 0.0;
};

/// The prediction set's rule (Planner::predict, docs/swarm.md section 8.2): model m of `e` is a member when its
/// weight is not below `weight_min`, and always for the windowed fit (exact reports) with two reports or more.
bool inPredictionSet(const MotionEstimate& e, MotionModel m, double weight_min) noexcept;
/// The tube the members of `e` are predicted with, into `tube` (the strategy's on entry): for the windowed fit, its
/// acceleration sigma (times sigma_scale) raises the deviation bound (a_h, a_v) and is taken out of `adjusted`, which
/// is returned; otherwise `tube` and `e` as they are. `airframe` is the intruder class the strategy knows (the planner
/// and the track log pass the ownship's limits): a misfit's a_h and a_v are at least a reaction's within one decision period at that
/// airframe's limits and the intruder's speed V: hypot(min(V turn_rate_max, g tan bank_max), acceleration_max) and
/// V elevation_rate_max (docs/swarm.md section 8.3). No allocation.
const MotionEstimate& memberTube(const MotionEstimate& e, TubeParams& tube, MotionEstimate& adjusted,
                                 const model::FixedWingLimits& airframe) noexcept;

class Planner;

/// The buffers one decision's predictions live in: per prediction slot its path, node tubes and bounds, per intruder
/// the estimate with its misfit taken into the tube, and margin()'s pruning cache. A planner's predict() fills it
/// whole; nothing in it survives to the next decision.
class PlannerWorkspace {
 public:
  /// Room for `slots` predictions of `nodes` nodes ds_s apart and `intruders` estimates: allocates only when it has
  /// less (or paths of another node spacing), so a workspace is the largest capacity it has been asked for.
  void reserve(std::size_t slots, std::size_t intruders, std::size_t nodes, double ds_s);
  /// The planner whose predictions it holds (the last to predict() in it), nullptr before any.
  const Planner* holder() const noexcept { return holder_; }

 private:
  friend class Planner;
  std::vector<IntruderPrediction> predictions_;
  std::vector<MotionEstimate> misfits_;
  std::vector<Vec3> cache_p_, cache_v_;  // margin()'s pruning: the last path evaluated
  std::vector<double> cache_bound_;      // and each prediction's lower bound on its clearance
  const Planner* holder_ = nullptr;
};

/// The predictions of one decision and the searches over them.
class Planner {
 public:
  /// Where the predictions of a decision live: kOwn, in the planner (sized at construction); kThread, in the
  /// calling thread's workspace, shared by every kThread planner of that thread and sized at a predict() to the
  /// largest capacity it has seen (the first decision of a planner larger than any before on the thread allocates,
  /// the next ones nothing). With kThread, predictions() and the margins and searches read the predictions of the
  /// last predict() of any kThread planner on the calling thread: call them within the decision that predicted
  /// (predictions() is empty once another planner has predicted there since).
  enum class Workspace { kOwn, kThread };
  Planner() = default;
  /// `persistence_s`: the tracker's CA persistence (TrackerParams::acceleration_persistence_s).
  Planner(const PlannerParams& params, const TubeParams& tube, const model::FixedWingLimits& limits, double t_sam_s,
          double alert_m, std::size_t max_intruders, double persistence_s, Workspace workspace = Workspace::kOwn);

  /// Rebuilds the set of intruder predictions from the tracker's estimates. With the windowed fit (exact reports), an
  /// intruder with two reports or more has every motion model in the set (its manoeuvre may end or go on), and the
  /// fit's acceleration sigma raises its tube's deviation bound (a_h, a_v) instead of growing with s^2; filtered
  /// estimates keep model_weight_min and their tube as tubeRadius gives it. Throws PreconditionError beyond the
  /// capacity.
  void predict(std::span<const MotionEstimate> estimates);
  std::span<const IntruderPrediction> predictions() const noexcept {
    if (ws().holder_ != this) return {};
    return {ws().predictions_.data(), count_};
  }
  Workspace workspace() const noexcept { return shared_ ? Workspace::kThread : Workspace::kOwn; }

  /// Worst margin (clearance - A_t) of a path over the set, from look-ahead s_from; +infinity with no intruder.
  double margin(const SampledPath& path, double s_from = 0.0) const noexcept;
  /// Margin of holding `c` from `start` (the path is left in scratch()).
  double holdMargin(const OwnshipKinematics& start, const HoldCommand& c, double s_from = 0.0) const noexcept;
  /// Margin of the plan-tracking law from `start` at plan time plan_t_s (the path is left in scratch()).
  double trackMargin(const OwnshipKinematics& start, const core::PlannedPath& plan, double plan_t_s,
                     double lookahead_s) const noexcept;

  /// The search, in Table 1's order, with the episode's side lock (0: free; the result says what it used). Changes
  /// are measured from `reference`, the command the ownship would fly without intruders (the way back to the plan):
  /// the chosen command is the clear one nearest to it, so a manoeuvre shrinks back as the conflict eases.
  /// `previous`: the last decision's result, if the last decision was an avoidance one; its boundary is tracked
  /// from where it was (the scan from the reference runs when it has moved by more than a scan step).
  /// `prefer_vertical` (0: Table 1's order; otherwise its sign, a vertical side): after a heading resolution on the
  /// locked side, an elevation resolution on that side is taken instead when its change, weighted by its time to
  /// undo (|sin th_opp| / |sin th_opp - sin th_0|, th_opp the opposite limit), is smaller than the heading's angle;
  /// with no heading clear on the locked side, Table 1's elevation step searches that side only (es-robust in a
  /// crowd under a right-of-way rule: the rule's sense against the nearest intruder, docs/swarm.md 6.2.6).
  PlanResult solve(const OwnshipKinematics& start, const HoldCommand& reference, core::SideLock lock,
                   const PlanResult* previous = nullptr, int prefer_vertical = 0) const noexcept;

  /// The look-ahead of predict, margin, holdMargin, trackMargin and solve from the next predict() on: the nodes within
  /// min(horizon_s, params().horizon_s), the node buffers the constructor sized being reused (nothing allocated;
  /// params().horizon_s gives the whole horizon back). A search over it is the one a planner constructed with that
  /// horizon_s makes, bit for bit. Call predict() after it: until then the predictions are those of the look-ahead
  /// they were made over. Throws PreconditionError unless horizon_s is finite and > 0.
  void setHorizon(double horizon_s);
  /// The look-ahead in use (setHorizon; params().horizon_s at construction).
  double horizon() const noexcept { return horizon_s_; }

  const SampledPath& scratch() const noexcept { return scratch_; }
  std::size_t nodes() const noexcept { return nodes_; }
  const OwnshipPredictor& predictor() const noexcept { return predictor_; }
  /// The wind the ownship's paths are predicted in (OwnshipPredictor::setWind); starts are then air states.
  void setWind(const Vec3& wind_mps) noexcept { predictor_.setWind(wind_mps); }
  double alert() const noexcept { return alert_m_; }
  /// The volume the tube test keeps clear (core/well_clear.hpp; sim::Scenario::well_clear). The sphere, the
  /// default, is the test above: the clearance to each tube against A_t, on the Hermite curves. A cylinder or do365
  /// is taken with its distances times A_t / r_safe (`inflation`, 1 + c_r) and widened by the tube's radius: at
  /// every node k of the paths the margin is volumeMarginAt of the ownship's and the intruder model's states there,
  /// and a path's margin is the least over the nodes (from s_from's), the Hermite curves between them (do365's
  /// switches found as polynomial roots there: docs/design.md, "Who avoids which volume") and the set. Throws
  /// PreconditionError on an invalid volume or an inflation not finite and >= 1.
  void setVolume(const core::WellClearVolume& volume, double inflation);
  const core::WellClearVolume& volume() const noexcept { return volume_; }
  /// The margin of one node against the inflated volume, in metres: max(r - tube - D, |s_z| - tube - Z) with D and
  /// Z the inflated volume's thresholds (WellClearVolume::thresholds, so do365's D grows with the closing speed);
  /// >= 0 exactly when the intruder's tube there lies on or outside the volume's boundary.
  double volumeMarginAt(const Vec3& own_p, const Vec3& own_v, const Vec3& b_p, const Vec3& b_v, double tube_r_m) const noexcept;
  const PlannerParams& params() const noexcept { return params_; }

  /// Deciding later (docs/robust.md section 4, "Deciding later"). The deferral D: flying the way back for D before
  /// the resolution starts, D = `defer_s` rounded up to whole node spacings (0: no deferral). Sizes the deferral's
  /// buffers (call it when the planner is built, not per decision). Throws PreconditionError unless defer_s is
  /// finite, >= 0 and below params().horizon_s.
  void setDeferral(double defer_s);
  /// The deferral in use (setDeferral), whole node spacings.
  double deferral() const noexcept { return static_cast<double>(defer_nodes_) * ds_; }
  /// Margin over the set of one composite path: `way_back` held from `start` for the deferral (the model a sample
  /// at a time, OwnshipPredictor::step: what the ownship flies until the decision after it when it holds the way
  /// back's command), then `c` held from there (OwnshipPredictor::hold) to the horizon; the path is left in
  /// scratch(). With no deferral, holdMargin(start, c).
  double deferredMargin(const OwnshipKinematics& start, const HoldCommand& way_back, const HoldCommand& c) const noexcept;
  /// Whether the resolution can wait: a clear change from `way_back` started at the deferral's end, against this
  /// decision's set, over composite paths (deferredMargin). The heading (elevation and speed kept), then the
  /// elevation (heading and speed kept), Table 1's first two searches, each on the locked side or, free, on the
  /// last decision's side first and then the other: the first clear one found answers, resolved to the boundary as
  /// solve's are, within params().max_evaluations. Status kOk with the command found (at_reference: the way back's
  /// own command, held from the deferral's end, is clear); kInfeasible when none is clear (or the way back for the
  /// deferral is itself in conflict, or there is no deferral). `previous`: the last decision's deferred result:
  /// when it is a change and still clear from this deferral's end it is the answer (one evaluation; its margin now
  /// in margin_m), else its boundary is tracked from where it was.
  PlanResult solveDeferred(const OwnshipKinematics& start, const HoldCommand& way_back, core::SideLock lock,
                           const PlanResult* previous = nullptr) const noexcept;

 private:
  // The deferral's composite paths: the way back's nodes up to the deferral (the prefix) and the state it ends in.
  void deferredStart(const OwnshipKinematics& start, const HoldCommand& way_back) const noexcept;
  double deferredHoldMargin(const HoldCommand& c) const noexcept;
  std::size_t defer_nodes_ = 0;
  mutable std::vector<Vec3> defer_p_, defer_v_;  // the prefix's nodes, 0 .. defer_nodes_
  mutable OwnshipKinematics defer_start_;
  // The smallest change of one parameter (heading offset, elevation, speed) from `from` towards `to` whose margin is
  // >= 0, resolved to the boundary; false when none in [from, to] is clear. `hint`: the last decision's value, with
  // `hint_slope` its boundary's |d margin / dx| (0: unknown); a resolved boundary leaves its own in boundary_slope_.
  template <class MarginOf>
  bool smallestClear(MarginOf&& margin_of, double from, double to, double step, double lipschitz,
                     std::optional<double> hint, double hint_slope, double& x, double& m, int& evaluations) const noexcept;
  template <class MarginOf>
  core::Bracket resolveBoundary(MarginOf&& margin_of, double a, double ma, double b, double mb, int& evaluations) const noexcept;
  PlanResult bestEffort(const OwnshipKinematics& start, const HoldCommand& reference, bool inside) const noexcept;
  // Sets mode and sides from the command's change against the reference.
  void classify(PlanResult& r, const HoldCommand& reference) const noexcept;

  // The node test of a cylinder or do365 (setVolume).
  double volumeMargin(const SampledPath& path, double s_from) const noexcept;
  PlannerParams params_;
  TubeParams tube_;
  core::WellClearVolume volume_;  // the sphere: the tube clearance against A_t
  core::WellClearVolume alert_volume_;  // volume_ scaled by the inflation
  OwnshipPredictor predictor_;
  double t_sam_s_ = 1.0;
  double ds_ = 1.0;
  double alert_m_ = 0.0;
  double horizon_s_ = 0.0;     // the look-ahead in use (setHorizon), <= params_.horizon_s
  std::size_t nodes_ = 0;      // the nodes within it
  std::size_t max_nodes_ = 0;  // within params_.horizon_s: the buffers' size
  NodeTables tables_;
  // The predictions, the misfit estimates they point to and margin()'s cache (PlannerWorkspace): own_, or the
  // thread's with shared_.
  PlannerWorkspace& ws() const noexcept;
  mutable PlannerWorkspace own_;
  bool shared_ = false;
  std::size_t max_intruders_ = 0;  // the capacity: intruders, and kMotionModels prediction slots each
  std::size_t count_ = 0;
  mutable SampledPath scratch_;
  mutable bool cache_valid_ = false;
  mutable double cache_s_from_ = 0.0;
  mutable std::size_t cache_nodes_ = 0;
  // The cached path's line, exact or near one (SampledPath::lineDeviation): its first node (cache_nodes_ or more:
  // none), magnitude, deviations' slack in margin()'s distance (0 on an exact line) and, near a line, the chord's
  // velocity from its first node to its last (an exact line's is its nodes').
  mutable std::size_t cache_line_from_ = 0;
  mutable double cache_line_magnitude_ = 0.0;
  mutable double cache_line_slack_m_ = 0.0;
  mutable Vec3 cache_line_v_ = Vec3::Zero();
  mutable PathBounds own_bounds_;  // margin()'s path's, for clearance()'s pruning
  mutable double binding_s_ = 0.0;  // look-ahead of the worst clearance of the last margin()
  mutable std::size_t binding_prediction_ = 0;  // the prediction that gave it (margin() starts there)
  mutable double boundary_slope_ = 0.0;         // of the last boundary smallestClear resolved
  struct Seen {
    HoldCommand command;
    double margin_m;
  };
  mutable Seen best_seen_{{}, 0.0};  // the best command a search has evaluated
  mutable int budget_left_ = std::numeric_limits<int>::max();
};

}  // namespace deconflict::robust

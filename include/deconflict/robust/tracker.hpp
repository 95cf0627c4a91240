#pragma once
/// @file tracker.hpp
/// Intruder tracking for es-robust (docs/robust.md section 2): from the reports the ownship actually receives
/// (positions and velocities, never accelerations), a per-intruder estimate of its motion under three models:
///   - constant velocity (CV),
///   - constant turn (CT): constant horizontal speed and turn rate, constant climb rate (a helix),
///   - constant acceleration (CA): an acceleration vector that persists, fading with a correlation time (Singer's
///     manoeuvre model, 1970: a(s) = a0 exp(-s / tau)), so that a prediction never runs to speeds no aircraft
///     flies (a constant 1.5 m/s^2 for 60 s would add 90 m/s),
/// with a plausibility weight per model.
///
/// Method, two estimators for two kinds of report:
///   - exact reports (a report stating, or nominally having, zero sigmas: perfect sensing): a windowed fit over the
///     last reports (at most `window`, none older than `max_age_s`), exact for every model that holds (two reports
///     give a constant turn rate to round-off, the test in tests/robust);
///   - noisy reports (sigma > 0): an interacting-multiple-model filter (Blom and Bar-Shalom 1988) of the same three
///     models: CV and CA on the state [p, v, a, b] per axis (b: the report's correlated position error), filtered
///     per axis; CT as a nearly-coordinated turn with the turn rate in its state, [p_x, p_y, v_x, v_y, w, b_x, b_y]
///     (an EKF step: the exact turn at w, w walking at turnAccelerationDensity / |v_h|^2, within a_max / |v_h|),
///     vertically CV's axis. Mixing converts between the spaces (a = w x v one way, w = (v x a)_z / |v_h|^2 the
///     other, linearised). Switching: at a rate 1 / acceleration_persistence_s the mode is redrawn from the stated
///     prior (not manoeuvring with non_manoeuvring_probability, else CT or CA alike), which the first report starts
///     from too. Process noise from the stated physical bounds of TrackerParams, each report filtered at the time it
///     describes (an older report than the newest re-runs the filter from the state before it), the estimate the
///     filter predicted from the newest report to the update's time as a step would (mixed by the switching over
///     that age). The cross-axis covariance of CV's and CA's axes, and of CT's horizontal with its vertical, is
///     dropped (each block is kept; CT's horizontal is handed on per axis).
///
/// Young tracks: the filter's own posterior about a manoeuvre under way at first sight is the prior's (sigma_m per
/// axis for CA's acceleration, sigma_m / |v_h| for CT's turn rate) until the reports show otherwise. The estimate
/// handed to the predictor holds no more of it than a manoeuvre begun since first sight can have built, Singer's
/// sigma_m^2 (1 - exp(-2 T / tau)) per axis with T = MotionEstimate::tracked_s (CA's acceleration and CT's turn rate
/// capped at the newest report, before the prediction to the update, and the spread again at the update; their rows
/// scaled, so the spread stays a covariance): what is beyond it is about a manoeuvre begun before first sight, which
/// the tube treats as it treats one begun after the decision (a settled track's tube holds neither; perfect sensing's
/// one-report fit is CV alone), the next reports showing it. The filter's own state keeps its posterior (the next
/// report is filtered from it); settled tracks (T of tens of seconds) are not changed.
///
/// Model plausibility: the fit's weighted residual sum of squares of each model over the window, turned into a
/// weight exp(-chi2 / 2) with a penalty of one unit of chi2 per fitted parameter beyond CV's (an AIC-like
/// preference for the simpler model), normalised, residuals floored at `sigma_floor`; the filter's mode
/// probabilities.
///
/// Tracks are keyed by IntruderState::id, start at the first report, survive gaps and intruders that appear late,
/// and are dropped after `drop_after_s` of silence. Capacity is fixed at construction; nothing is allocated
/// afterwards.
///
/// Report times: a report describes its intruder at IntruderState::time_s (NaN: at the update's own time), which is
/// earlier than the decision when the sensor has latency, and a report that is held between rare updates comes
/// again, unchanged, at the following decisions: it adds nothing (its track stays alive). A report older than the
/// track's newest is put in its place (the fit's window stays in time order; the filter re-runs from its state after
/// the newest report before it, or starts on the late report when that one was exact, through every newer report as
/// time order would have: the estimate is the one of the same reports in time order); one older than every report
/// held, or older than max_age_s at its update, is stale and adds nothing. The fit's estimate is carried from its newest report to the update's time along each model
/// (age_s), its sigmas growing with it; the filter's is each model predicted there (its covariance growing by the
/// process noise), so that a prediction starts at the decision (with perfect sensing age_s = 0).
///
/// Per-report accuracy: a report that states its own sigmas (NACp / NACv, a radar track's, a .daa SUM column) is
/// weighed by them: in the fit the larger of its horizontal and vertical figure with the navigation sigma in
/// quadrature, in the filter per axis, without the navigation sigma (which is the ownship's, not the report's: it is
/// added to the estimate's spread, the geometry being relative); one that states nothing by the nominal sigmas of
/// TrackerParams (which include the navigation part; the filter takes it out).
///
/// Simplifications: the fit's weights take reports as independent; a position error correlated over
/// position_correlation_s enters the fit's position sigma only (the weighted mean's true variance), the filter as
/// its Gauss-Markov state b. The filter's axes are independent (the cross-axis covariance is dropped).

#include <deconflict/core/avoidance.hpp>

#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <variant>
#include <vector>

namespace deconflict::robust {

enum class MotionModel { kConstantVelocity, kConstantTurn, kConstantAcceleration };
inline constexpr std::size_t kMotionModels = 3;

inline constexpr int kMaxWindow = 64;

struct TrackerParams {
  int window = 5;                    ///< reports per fit, in [2, kMaxWindow]
  double max_age_s = 6.0;            ///< reports older than this (relative to the newest) leave the fit
  double drop_after_s = 5.0;         ///< a track without a report for this long is dropped
  double position_sigma_m = 0.0;     ///< 1-sigma noise of a reported position (0: exact sensing)
  double velocity_sigma_mps = 0.0;   ///< 1-sigma noise of a reported velocity (0: exact sensing)
  /// The ownship's own navigation error (1-sigma), added in quadrature to the accuracy a report states of itself
  /// (IntruderState::position_sigma_h_m and the rest): the geometry that matters is relative. A report that states
  /// nothing is taken at position_sigma_m and velocity_sigma_mps, which include it already.
  double nav_position_sigma_m = 0.0;
  double nav_velocity_sigma_mps = 0.0;
  /// Correlation time of the reports' position errors (first-order Gauss-Markov; 0: white). Averaging correlated
  /// reports does not shrink their error as averaging independent ones does: the estimate's position sigma counts
  /// the correlation exp(-|t_i - t_j| / tau) between the reports it averages.
  double position_correlation_s = 0.0;
  /// Residual floor of the model test (m/s): exact reports still leave round-off and the unmodelled part of a
  /// real motion; 0.05 m/s is far above round-off and far below what separates the models after 2 s (a 1 deg/s
  /// turn at 50 m/s moves the velocity by 0.9 m/s per second).
  double sigma_floor_mps = 0.05;
  /// tau of the CA model's fading acceleration: the velocity change it predicts is at most a0 tau. Singer gives
  /// 10-20 s for an evasive manoeuvre and about 60 s for a lazy turn; 20 s.
  double acceleration_persistence_s = 20.0;
  // ---- the filter's physical bounds (docs/robust.md section 2) ----
  /// Acceleration no model explains, per horizontal axis and vertically (1-sigma of a white acceleration, m/s^2):
  /// the tube's a_h and a_v (TubeParams), the same bound of the same departure.
  double unmodelled_acceleration_h_mps2 = 0.5;
  double unmodelled_acceleration_v_mps2 = 0.25;
  /// A manoeuvre's acceleration (Singer 1970): uniform in [-a_max, a_max] when manoeuvring, zero otherwise, with
  /// a_max = g tan(manoeuvre_bank) horizontally (a coordinated turn at that bank) and half of it vertically; the
  /// CA model's RMS acceleration sigma_m^2 = a_max^2 (1 - non_manoeuvring_probability) / 3, its jerk spectral
  /// density 2 sigma_m^2 / acceleration_persistence_s; the CT model's turn acceleration changes with the same.
  double manoeuvre_bank_rad = 0.5235987755982988;  ///< 30 deg: the bank of a steep routine turn
  double non_manoeuvring_probability = 0.5;
  /// How steadily a turn is held (the CT model's turn-rate process noise): over a turn's mean sojourn
  /// (acceleration_persistence_s) its bank wanders by this much (1-sigma), so its cross-track acceleration g tan(bank)
  /// by about g x this, a random walk of density (g x turn_bank_wander)^2 / acceleration_persistence_s (m^2/s^5), the
  /// turn rate's (that over |v_h|^2). 2 deg: an autopilot or a pilot holding a bank (entering and leaving a turn is
  /// the models' switching, and a bank change in progress is CA's manoeuvre, not CT's wander).
  double turn_bank_wander_rad = 0.03490658503988659;
  /// Throws PreconditionError naming the field, its value and the rule.
  void validate() const;
};

/// The motion of one intruder as the tracker sees it, at the time of its newest report.
/// Its state fields describe the time of the last update, t_s + age_s (the decision that fed it).
struct MotionEstimate {
  int id = -1;
  double t_s = 0.0;                   ///< time of the newest report (the time it describes)
  double age_s = 0.0;                 ///< how long before the last update that was: the state is carried this far
  int reports = 0;                    ///< reports in the fit
  Vec3 position_m = Vec3::Zero();     ///< CV's position, smoothed along the fitted motion
  Vec3 velocity_mps = Vec3::Zero();   ///< CV's velocity
  double turn_rate_rad_s = 0.0;       ///< CT: horizontal turn rate
  double horizontal_speed_mps = 0.0;  ///< CT: horizontal speed
  double heading_rad = 0.0;           ///< CT: heading
  double climb_rate_mps = 0.0;        ///< CT: vertical speed
  Vec3 ct_offset_m = Vec3::Zero();    ///< CT: its position minus position_m (the models part over age_s; 0 at age 0)
  Vec3 ca_offset_m = Vec3::Zero();    ///< CA: likewise
  Vec3 ca_velocity_mps = Vec3::Zero();  ///< CA: velocity
  Vec3 acceleration_mps2 = Vec3::Zero();  ///< CA: acceleration
  double acceleration_persistence_s = 20.0;  ///< CA: its correlation time (TrackerParams)
  std::array<double, kMotionModels> weight{1.0, 0.0, 0.0};  ///< plausibility per MotionModel, sums to 1
  // 1-sigma uncertainty of the estimate itself (from the fit; 0 with exact reports).
  double position_sigma_m = 0.0;
  double velocity_sigma_mps = 0.0;
  double acceleration_sigma_mps2 = 0.0;  ///< of CA's acceleration, and CT's V * sigma(turn rate)
  /// The filter's estimate (noisy reports): its covariance, per model and axis (x, y, z), of [p, v, a] at the
  /// update's time, which the tube grows from (prediction.hpp). Unused (false) for the exact fit, whose sigmas are
  /// the three above.
  bool filtered = false;
  struct Spread {
    double pp = 0.0, pv = 0.0, vv = 0.0, pa = 0.0, va = 0.0, aa = 0.0;  ///< the symmetric 3x3's upper triangle
  };
  std::array<std::array<Spread, 3>, kMotionModels> spread{};
  double turn_rate_sigma_rad_s = 0.0;  ///< CT's turn-rate 1-sigma (the filter: its state's own)
  /// The filter: how long it has had the track at the update (its first report to the update's time).
  double tracked_s = 0.0;
};

/// Tracks of up to `capacity` intruders.
class Tracker {
 public:
  /// Throws PreconditionError on bad params or capacity 0.
  Tracker(const TrackerParams& params, std::size_t capacity);

  /// Takes the reports seen at time t_s (one per intruder seen; ids must be >= 0 and distinct; each describes its
  /// time_s <= t_s, NaN meaning t_s). Tracks silent for drop_after_s are dropped first. Throws PreconditionError on
  /// a non-finite report, a report time after t_s, a time not after the previous update's, a negative or repeated
  /// id, or more simultaneous tracks than the capacity.
  void update(double t_s, std::span<const core::IntruderState> reports);

  /// The estimates of the live tracks, in the order of their first report.
  std::span<const MotionEstimate> estimates() const noexcept { return {estimates_.data(), live_}; }
  /// The estimate of intruder `id`, or null.
  const MotionEstimate* find(int id) const noexcept;
  double lastUpdate() const noexcept { return last_t_; }
  const TrackerParams& params() const noexcept { return params_; }

 private:
  struct Report {
    double t_s;
    Vec3 p, v;
    double heading_rad;  // of v, computed once when the report arrives
    double speed_h_mps;  // |v_h|
    double sigma_p;      // its position and velocity 1-sigma (stated, or the nominal), the navigation's included
    double sigma_v;
    // The filter's: per axis (x, y, z) 1-sigma of the report itself (stated, or the nominal) and of its white part.
    std::array<double, 3> report_p, white_p, sigma_v_axis;
  };
  // The filter's state per model and axis: [p, v, a, b] (b: the report's correlated position error; 0 when white).
  struct Imm {
    double t_s = 0.0;
    double start_s = 0.0;  // the first report's time (the track's first sight by the filter)
    std::array<double, kMotionModels> mu{};
    std::array<std::array<Eigen::Vector4d, 3>, kMotionModels> x{};
    std::array<std::array<Eigen::Matrix4d, 3>, kMotionModels> P{};
    // CT's horizontal state, the turn rate in it (a nearly-coordinated turn): [p_x, p_y, v_x, v_y, w, b_x, b_y];
    // its vertical axis is x[CT][2] (CV's). x[CT][0..1] are unused.
    Eigen::Matrix<double, 7, 1> turn_x = Eigen::Matrix<double, 7, 1>::Zero();
    Eigen::Matrix<double, 7, 7> turn_P = Eigen::Matrix<double, 7, 7>::Zero();
  };
  // An Imm as a track keeps it (docs/swarm.md section 6.5): the filter's state after a report, in 138 doubles
  // instead of an Imm's 241, every value the filter reads kept bit for bit. Kept: t_s, start_s, mu; CV's and CA's
  // [p, v, a, b] per axis and CT's vertical one with the upper triangles of their covariances (every covariance the
  // filter keeps is exactly symmetric: filterStep stores 0.5 (P + P^T), filterStart sets both halves); CT's turn_x
  // and its covariance's upper triangle. Not kept: x[CT][0..1] and P[CT][0..1], which the filter never reads from a
  // kept state (filterPredict and filterEstimate rebuild them from turn_x by fromTurn), unpacked as zeros. A state
  // filterStart made (whose turn covariance J B J^T need not be exactly symmetric) is kept as the report it was
  // started on, and unpacked by starting on it again.
  static constexpr std::size_t kPackedImm = 5 + 3 * 3 * 14 - 2 * 14 + 7 + 28;
  using PackedImm = std::variant<std::array<double, kPackedImm>, Report>;
  struct Track {
    int id = -1;
    double last_s = 0.0;
    std::size_t count = 0;  // reports held (<= window)
    std::size_t head = 0;   // index of the newest in the ring
    bool filtering = false;  // the filter holds the newest report (it was noisy): its state is after[head]
    std::vector<Report> ring;
    // The filter's state after each ring report (the state an older report restarts from), packed. While filtering,
    // after[head] is the filter's current state.
    std::vector<PackedImm> after;
  };
  void pack(const Imm& f, PackedImm& out) const noexcept;
  void unpack(const PackedImm& in, Imm& f) const noexcept;
  void fit(const Track& track, MotionEstimate& out) const noexcept;
  static void carry(MotionEstimate& e, double age_s) noexcept;
  // A report the filter takes (a sigma > 0); an exact one goes to the fit and ends the filter's run.
  static bool isNoisy(const Report& r) noexcept { return r.sigma_p > 0.0 || r.sigma_v > 0.0; }
  // The filter: started on a report, or moved to it and updated by it.
  void filterStart(Imm& f, const Report& r) const noexcept;
  void filterStep(Imm& f, const Report& r) const noexcept;
  // The filter's prediction over dt (the models mixed by the switching, each predicted; out.mu the predicted
  // probabilities), the correlated errors' stationary variances per axis `bias_var` (0: not grown).
  void filterPredict(const Imm& f, double dt, const std::array<double, 3>& bias_var, Imm& out) const noexcept;
  // The variance of a manoeuvre's acceleration (per horizontal axis, or vertically) that one begun `tracked_s`
  // after first sight can have built: Singer's sigma_m^2 (1 - exp(-2 tracked_s / tau)).
  double manoeuvreCap(bool vertical, double tracked_s) const noexcept;
  // CA's acceleration and CT's turn rate (its cross-track acceleration over |v_h|^2) capped at manoeuvreCap, their
  // rows and columns scaled.
  void capManoeuvre(Imm& f, double tracked_s) const noexcept;
  // The estimate at t_s from the filter's state (after[head]).
  void filterEstimate(const Track& track, double t_s, MotionEstimate& out) const noexcept;

  TrackerParams params_;
  std::vector<Track> tracks_;  // live tracks first, in first-report order
  std::vector<MotionEstimate> estimates_;
  std::size_t live_ = 0;
  double last_t_ = -std::numeric_limits<double>::infinity();
  // The filter's constants from the params (per horizontal axis [0] and vertically [1]).
  std::array<double, 2> unmodelled_var_{}, jerk_density_{}, manoeuvre_var_{};
  double turn_density_ = 0.0;  // CT's cross-track acceleration walk (turnAccelerationDensity)
  std::array<double, kMotionModels> mode_prior_{};  // the models' prior: P_0, (1 - P_0) / 2 each
  double a_max_h_ = 0.0;  // the manoeuvre's acceleration bound, g tan(manoeuvre_bank): CT's turn rate is within a_max / V
};

/// The filter's process model of one axis (state [p, v, a]) over dt_s: its transition and process noise, for model
/// m (CT at turn rate w; the vertical axis of CT is CV's). What the tracker's CV and CA predict with; the
/// consistency tests fly their truth by it. CT's F is the exact coordinated turn at w per axis (da/dt = -w^2 v, exact
/// when a = w x v), its Q the unmodelled acceleration only: the turn rate's own walk is turnAccelerationDensity's,
/// which the tracker's CT filter carries in its turn-rate state.
struct AxisTransition {
  Eigen::Matrix3d F;
  Eigen::Matrix3d Q;
};
AxisTransition axisTransition(const TrackerParams& params, MotionModel m, bool vertical, double dt_s, double w) noexcept;
/// The manoeuvre's horizontal acceleration bound a_max = g tan(manoeuvre_bank_rad): CT's turn rate stays within a_max / V.
double manoeuvreAcceleration(const TrackerParams& params) noexcept;
/// Singer's sigma_m^2 of a manoeuvre's acceleration, horizontally (per axis) or vertically (tracker.hpp).
double manoeuvreAccelerationVariance(const TrackerParams& params, bool vertical) noexcept;
/// CT's cross-track acceleration random walk, (g turn_bank_wander)^2 / acceleration_persistence_s (m^2/s^5): the
/// turn rate w walks with density this / |v_h|^2.
double turnAccelerationDensity(const TrackerParams& params) noexcept;

/// Position and velocity of an estimate's model `m` at `s` seconds after the time its state describes (s >= 0).
void predictState(const MotionEstimate& e, MotionModel m, double s, Vec3& position_m, Vec3& velocity_mps) noexcept;

}  // namespace deconflict::robust

#pragma once
/// @file baselines.hpp
/// The strategies ES is compared against (docs/baselines.md), behind strategies::Strategy: `fftc` and `dapf`
/// (reconstructed: our derivation where the sources could not be read), `orca` (RVO2-3D) and `mvp` (BlueSky),
/// both published. Each has a parameter struct with defaults; `fromContext` applies the scenario's
/// `strategy_params.<name>` overrides (SI values) and validates them, throwing std::invalid_argument that names
/// the strategy, the key, its value and the rule. decide() never allocates: buffers are sized from
/// StrategyContext::max_intruders at construction, and more intruders than that throw PreconditionError.
/// A parameter whose default is 0 = "derived" (from the model limits or the avoidance block) is resolved at
/// construction; params() and parameters() report the value in use.
///
/// The volume they avoid: StrategyContext::well_clear. The sphere (the default) is each one's own geometry, as it
/// always was; a cylinder or do365 is replaced by a surrogate that holds it (a cylinder, then the ellipsoid that
/// turns into a sphere under T = diag(1, 1, s)), in whose space each runs its sphere geometry (docs/design.md, "The
/// baselines and the well-clear volume"; FFTC's and ORCA's radius_m scale the volume's distances by radius / r_safe).
///
/// Shared simplification: outside their avoidance logic the baselines fly the plan with a proportional pull back
/// to the planned position, v = v_plan(t + t_sam) + k_return (p_plan(t) - p) (core::PlannedPath::returnVelocity). The
/// sources have no recovery phase; this is the "back to the plan" of docs/baselines.md section 1, the same for all four.

#include <deconflict/core/plan.hpp>
#include <deconflict/core/well_clear.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/strategies/strategy.hpp>

#include <cstddef>
#include <utility>
#include <vector>

namespace deconflict::strategies {

// ---------------------------------------------------------------------------------------------------------- FFTC
/// FFTC (reconstructed; Zhang et al. 2019, body unread): collision-cone sliding mode with a fast finite-time
/// reaching law and a disturbance observer, in the collision plane of r = P_b - P_a and V = V_b - V_a.
struct FftcParams {
  double k1_1_s = 1.0;              ///< linear reaching gain
  double k2 = 0.5;                  ///< power reaching gain (units 1/s^(2 - alpha))
  double alpha = 0.5;               ///< power of the reaching law, in (0, 1)
  double l_1_s = 5.0;               ///< observer gain
  double a_max_mps2 = 0.0;          ///< lateral acceleration limit; 0 = plan speed x the model's turn-rate limit
  double reference_filter_s = 1.0;  ///< time constant of the filtered finite difference d2lambda*/dt2
  double radius_m = 0.0;            ///< cone radius R; 0 = the alert threshold A_t
  double return_gain_1_s = 0.05;    ///< plan pull-back gain (shared baseline behaviour)
  static FftcParams fromContext(const StrategyContext& context);
  ParameterList list() const;
};

/// The sampled disturbance observer of FFTC. The continuous observer d_hat = z + l V_l,
/// dz/dt = -l (z + l V_l) + l (V_r dlambda/dt + u) makes d(d_hat)/dt = l (d - d_hat); with l = 5 1/s and
/// t_sam = 1 s its Euler step (l t_sam = 5 > 2) is unstable, so we use the exact zero-order-hold equivalent
/// d_hat(k) = a d_hat(k-1) + (1 - a) d_meas(k), a = exp(-l t_sam), where d_meas is the sampled intruder
/// acceleration along e_l (the derivative the continuous observer differentiates implicitly; fftcMeasuredDisturbance).
/// d_hat(0) = 0, which is z(0) = -l V_l(0).
struct FftcObserver {
  double d_hat_mps2 = 0.0;
  void update(double measured_mps2, double l_1_s, double t_sam_s) noexcept;
};

/// d_meas of the observer: the intruder's velocity change over one sample along e_l, the unit normal to the LOS in
/// the collision plane of r = P_b - P_a and V = V_b - V_a (the horizontal normal to the left of the LOS when V is
/// along r), divided by t_sam.
double fftcMeasuredDisturbance(const Vec3& relative_position_m, const Vec3& relative_velocity_mps,
                               const Vec3& own_velocity_mps, const Vec3& previous_intruder_velocity_mps,
                               const Vec3& intruder_velocity_mps, double t_sam_s) noexcept;

class FftcStrategy final : public Strategy {
 public:
  explicit FftcStrategy(const StrategyContext& context);
  std::string_view name() const noexcept override { return "fftc"; }
  Provenance provenance() const noexcept override { return Provenance::kReconstructed; }
  ParameterList parameters() const override { return params_.list(); }
  core::StrategyOutput decide(const core::StrategyInput& input) override;
  core::PlanSample plannedAt(double t_s) const noexcept override { return plan_.at(t_s); }
  Vec3 plannedPositionAt(double t_s) const noexcept override { return plan_.positionAt(t_s); }
  const FftcParams& params() const noexcept { return params_; }

 private:
  struct Track {
    FftcObserver observer;
    Vec3 previous_velocity_mps = Vec3::Zero();
    double previous_ref_rate_rad_s = 0.0;
    double ref_accel_rad_s2 = 0.0;
    bool seen = false;
    bool active = false;
  };
  FftcParams params_;
  core::PlannedPath plan_;
  double t_sam_s_;
  double a_max_mps2_;
  double radius_m_;
  double lookahead_s_;  // avoidance.lookahead_s (0: unlimited)
  double speed_max_mps_;
  core::WellClearVolume volume_;  // the chosen volume, distances times R / r_safe (the sphere: the cone of R)
  std::vector<Track> track_;
};

// ---------------------------------------------------------------------------------------------------------- DAPF
/// DAPF (reconstructed; Du et al. 2019 with the dynamic potential field of Ge and Cui 2002), with the paper's
/// gains. Acts on heading (rate limited by w_max) and speed.
struct DapfParams {
  double k_p_att = 0.1;
  double k_v_att = 0.1;
  double k_p_rep = 1700.0;
  double k_v_rep = 300.0;
  double k_damp = 0.35;
  double k_v = 800.0;
  double k_a = 10.0;
  double w_max_rad_s = degToRad(10.0);
  double rho_0_m = 2500.0;          ///< influence distance beyond r_safe (not in the paper; chosen, see docs)
  double a_max_mps2 = 0.0;          ///< braking acceleration of rho_m; 0 = the model's acceleration_max
  double min_clearance_m = 1.0;     ///< floor of rho - rho_m and of rho, so the field stays finite
  double return_gain_1_s = 0.05;
  static DapfParams fromContext(const StrategyContext& context);
  ParameterList list() const;
};

/// The repulsive force of one intruder (the Ge and Cui form, docs/baselines.md section 3); zero when it is not approaching or is
/// beyond the influence distance. Exposed for tests.
Vec3 dapfRepulsion(const DapfParams& p, double r_safe_m, double a_max_mps2, const Vec3& own_position_m,
                   const Vec3& own_velocity_mps, const core::IntruderState& intruder) noexcept;

class DapfStrategy final : public Strategy {
 public:
  explicit DapfStrategy(const StrategyContext& context);
  std::string_view name() const noexcept override { return "dapf"; }
  Provenance provenance() const noexcept override { return Provenance::kReconstructed; }
  ParameterList parameters() const override { return params_.list(); }
  core::StrategyOutput decide(const core::StrategyInput& input) override;
  core::PlanSample plannedAt(double t_s) const noexcept override { return plan_.at(t_s); }
  Vec3 plannedPositionAt(double t_s) const noexcept override { return plan_.positionAt(t_s); }
  const DapfParams& params() const noexcept { return params_; }

 private:
  DapfParams params_;
  core::PlannedPath plan_;
  model::FixedWingLimits limits_;
  double r_safe_m_;
  double t_sam_s_;
  double a_max_mps2_;
  double lookahead_s_;  // avoidance.lookahead_s (0: unlimited)
  std::size_t max_intruders_;
  core::WellClearVolume volume_;  // the chosen volume (the sphere: r_safe's, the field as it was)
  Vec3 previous_velocity_mps_ = Vec3::Zero();
  bool has_previous_ = false;
};

// ---------------------------------------------------------------------------------------------------------- ORCA
/// ORCA in 3-D as in RVO2-3D (published algorithm, our code). Against non-cooperative intruders the ownship
/// takes the whole change (responsibility 1).
struct OrcaParams {
  double neighbor_dist_m = 10000.0;
  int max_neighbors = 0;            ///< 0 = every intruder (max_intruders)
  double time_horizon_s = 60.0;
  double radius_m = 0.0;            ///< combined radius; 0 = r_safe (ownship a point against the safety sphere)
  double max_speed_mps = 0.0;       ///< 0 = the model's speed_max
  double responsibility = 1.0;      ///< f of (v - (V_a + f u)) . n >= 0; 1 against non-cooperative intruders
  double return_gain_1_s = 0.05;
  static OrcaParams fromContext(const StrategyContext& context);
  ParameterList list() const;
};

/// A half-space (v - point) . normal >= 0 of velocity space.
struct OrcaPlane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();
};

/// The ORCA half-space of one neighbour: relative position P = P_b - P_a, relative velocity W = V_a - V_b,
/// combined radius rho, horizon tau, time step for the already-overlapping branch. `u_out` is the smallest
/// change of W that takes it to the boundary of the truncated velocity obstacle (out of it when W is inside).
OrcaPlane orcaHalfSpace(const Vec3& relative_position_m, const Vec3& own_velocity_mps, const Vec3& relative_velocity_mps,
                        double radius_m, double time_horizon_s, double time_step_s, double responsibility,
                        Vec3* u_out = nullptr) noexcept;

/// The LP of RVO2-3D over planes[0, count): the velocity inside the ball of `max_speed` nearest `preferred`
/// that satisfies every half-space (incremental 3-D / 2-D / 1-D), else the one that minimises the largest
/// violation. `scratch` must hold `count` planes. Returns true when every half-space is satisfied.
bool orcaSolve(const OrcaPlane* planes, std::size_t count, double max_speed_mps, const Vec3& preferred_mps,
               OrcaPlane* scratch, Vec3& result) noexcept;

class OrcaStrategy final : public Strategy {
 public:
  explicit OrcaStrategy(const StrategyContext& context);
  std::string_view name() const noexcept override { return "orca"; }
  Provenance provenance() const noexcept override { return Provenance::kPublished; }
  ParameterList parameters() const override { return params_.list(); }
  core::StrategyOutput decide(const core::StrategyInput& input) override;
  core::PlanSample plannedAt(double t_s) const noexcept override { return plan_.at(t_s); }
  Vec3 plannedPositionAt(double t_s) const noexcept override { return plan_.positionAt(t_s); }
  const OrcaParams& params() const noexcept { return params_; }

 private:
  OrcaParams params_;
  core::PlannedPath plan_;
  model::FixedWingLimits limits_;
  double t_sam_s_;
  double radius_m_;
  double max_speed_mps_;
  double lookahead_s_;  // avoidance.lookahead_s (0: unlimited)
  std::size_t max_neighbors_;
  std::vector<OrcaPlane> planes_;
  std::vector<OrcaPlane> scratch_;
  std::vector<std::pair<double, std::size_t>> neighbors_;
  core::WellClearVolume volume_;  // the chosen volume, distances times radius / r_safe (the sphere: radius_m_)
};

// ----------------------------------------------------------------------------------------------------------- MVP
/// Modified Voltage Potential as in BlueSky (published algorithm, our code), against the safety sphere, or against
/// the chosen volume's surrogate cylinder (BlueSky's own zone shape: rpz and hpz).
struct MvpParams {
  double resolution_factor = 1.05;  ///< R_m = H_m = r_safe x this
  double lookahead_s = 300.0;       ///< conflict detection horizon (BlueSky default)
  bool heading_only = false;        ///< keep the speed and use the heading of the new velocity only
  bool horizontal_only = true;      ///< BlueSky's default horizontal resolution (no vertical term)
  double return_gain_1_s = 0.05;
  static MvpParams fromContext(const StrategyContext& context);
  ParameterList list() const;
};

/// BlueSky's MVP velocity change of one pair (to be subtracted from the ownship velocity), with the 10 m
/// head-on guard. `r_safe_m` is the detection zone; the resolution zone is r_safe x resolution_factor.
Vec3 mvpResolution(const MvpParams& p, double r_safe_m, const core::OwnshipState& own,
                   const core::IntruderState& intruder) noexcept;
/// The same against a cylinder `zone` (BlueSky's own protected zone: rpz = dthr, hpz = zthr, each times
/// resolution_factor), the vertical term's entry time the cylinder's.
Vec3 mvpResolution(const MvpParams& p, const core::WellClearVolume& zone, const core::OwnshipState& own,
                   const core::IntruderState& intruder) noexcept;

class MvpStrategy final : public Strategy {
 public:
  explicit MvpStrategy(const StrategyContext& context);
  std::string_view name() const noexcept override { return "mvp"; }
  Provenance provenance() const noexcept override { return Provenance::kPublished; }
  ParameterList parameters() const override { return params_.list(); }
  core::StrategyOutput decide(const core::StrategyInput& input) override;
  core::PlanSample plannedAt(double t_s) const noexcept override { return plan_.at(t_s); }
  Vec3 plannedPositionAt(double t_s) const noexcept override { return plan_.positionAt(t_s); }
  const MvpParams& params() const noexcept { return params_; }

 private:
  MvpParams params_;
  core::PlannedPath plan_;
  model::FixedWingLimits limits_;
  double r_safe_m_;
  double t_sam_s_;
  core::WellClearVolume volume_;  // the chosen volume (the sphere: r_safe's, the sphere's zone as it was)
  std::vector<char> active_;
};

}  // namespace deconflict::strategies

// FFTC, reconstructed (docs/baselines.md section 2): the sources' body could not be read, so this is a derivation with every
// element its abstract names. Collision plane of r = P_b - P_a and V = V_b - V_a; e_l along the part of V normal
// to the LOS (so sigma = sign V_l = +1), or, when V is along r, the horizontal normal to the left of the LOS
// (which makes an exact head-on a right turn, the core's tie-break).
#include "baseline_common.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deconflict::strategies {

namespace {
// Inside the cone radius the reference rate |V_r| R / (r sqrt(r^2 - R^2)) is undefined; r^2 - R^2 is floored at
// (1e-3 r)^2, which gives the largest (saturating) reference without a division by zero.
constexpr double kInsideFloor = 1e-3;

struct CollisionPlane {
  double r = 0.0;         // range
  Vec3 e_r, e_l;          // LOS and in-plane normal
  double v_r = 0.0;       // dr/dt
  double v_l = 0.0;       // r dlambda/dt (>= 0 by the choice of e_l)
  double speed = 0.0;     // |V|
};

CollisionPlane collisionPlane(const Vec3& r_vec, const Vec3& v_rel, const Vec3& own_velocity) noexcept {
  CollisionPlane c;
  c.r = r_vec.norm();
  if (c.r > detail::kTinyDistance) {
    c.e_r = r_vec / c.r;
  } else {  // coincident: take the ownship's direction as the LOS, any unit vector if it has none
    const double v = own_velocity.norm();
    c.e_r = v > detail::kTinySpeed ? Vec3(own_velocity / v) : Vec3::UnitX();
  }
  c.v_r = v_rel.dot(c.e_r);
  c.speed = v_rel.norm();
  const Vec3 normal = v_rel - c.v_r * c.e_r;
  const double n = normal.norm();
  if (n > detail::kTinySpeed) {
    c.e_l = normal / n;
  } else {
    // V along r (or zero): the horizontal plane; the normal to the left of the LOS.
    Vec3 left = Vec3::UnitZ().cross(c.e_r);
    if (left.norm() < 1e-9) left = Vec3::UnitY();  // vertical LOS: any horizontal normal
    c.e_l = left.normalized();
  }
  c.v_l = v_rel.dot(c.e_l);
  return c;
}

double measuredDisturbance(const CollisionPlane& c, const Vec3& previous_velocity_mps, const Vec3& velocity_mps,
                           double t_sam_s) noexcept {
  return (velocity_mps - previous_velocity_mps).dot(c.e_l) / t_sam_s;
}

double powSign(double s, double alpha) noexcept { return s == 0.0 ? 0.0 : std::copysign(std::pow(std::abs(s), alpha), s); }

}  // namespace

void FftcObserver::update(double measured_mps2, double l_1_s, double t_sam_s) noexcept {
  const double a = std::exp(-l_1_s * t_sam_s);
  d_hat_mps2 = a * d_hat_mps2 + (1.0 - a) * measured_mps2;
}

double fftcMeasuredDisturbance(const Vec3& relative_position_m, const Vec3& relative_velocity_mps,
                               const Vec3& own_velocity_mps, const Vec3& previous_intruder_velocity_mps,
                               const Vec3& intruder_velocity_mps, double t_sam_s) noexcept {
  return measuredDisturbance(collisionPlane(relative_position_m, relative_velocity_mps, own_velocity_mps),
                             previous_intruder_velocity_mps, intruder_velocity_mps, t_sam_s);
}

FftcParams FftcParams::fromContext(const StrategyContext& context) {
  FftcParams p;
  detail::ParamReader r(context, "fftc");
  r.readNonNegative("k1_1_s", p.k1_1_s);
  r.readNonNegative("k2", p.k2);
  r.readOpenUnit("alpha", p.alpha);
  r.readPositive("l_1_s", p.l_1_s);
  r.readNonNegative("a_max_mps2", p.a_max_mps2);
  r.readNonNegative("reference_filter_s", p.reference_filter_s);
  r.readNonNegative("radius_m", p.radius_m);
  r.readNonNegative("return_gain_1_s", p.return_gain_1_s);
  r.finish();
  return p;
}

ParameterList FftcParams::list() const {
  return {{"k1_1_s", k1_1_s},     {"k2", k2},
          {"alpha", alpha},       {"l_1_s", l_1_s},
          {"a_max_mps2", a_max_mps2}, {"reference_filter_s", reference_filter_s},
          {"radius_m", radius_m}, {"return_gain_1_s", return_gain_1_s}};
}

FftcStrategy::FftcStrategy(const StrategyContext& context)
    : params_(FftcParams::fromContext(context)),
      plan_(context.plan),
      t_sam_s_(context.guidance.t_sam_s),
      a_max_mps2_(params_.a_max_mps2 > 0.0 ? params_.a_max_mps2
                                           : context.plan.speed() * context.limits.turn_rate_max_rad_s),
      radius_m_(params_.radius_m > 0.0 ? params_.radius_m : context.guidance.avoidance.alertThreshold()),
      lookahead_s_(context.guidance.avoidance.lookahead_s),
      speed_max_mps_(context.limits.speed_max_mps),
      volume_(detail::strategyVolume(context, radius_m_ / context.guidance.avoidance.r_safe_m)),
      track_(context.max_intruders) {
  // params() reports the values in use, derived ones included.
  params_.a_max_mps2 = a_max_mps2_;
  params_.radius_m = radius_m_;
}

core::StrategyOutput FftcStrategy::decide(const core::StrategyInput& input) {
  detail::checkInput("FftcStrategy::decide", input, track_.size());
  const Vec3& p_a = input.own.position_m;
  const Vec3& v_a = input.own.velocity_mps;
  const double R = radius_m_;
  const bool sphere = volume_.kind == core::VolumeKind::kSphere;
  const double filter = params_.reference_filter_s > 0.0 ? std::exp(-t_sam_s_ / params_.reference_filter_s) : 0.0;

  // Every intruder's plane, observer and reference derivative are updated each sample, so they are warm when
  // the intruder becomes the controlled one.
  int controlled = -1;
  double controlled_tau = std::numeric_limits<double>::infinity();
  double u = 0.0;
  Vec3 e_l_controlled = Vec3::Zero();
  for (std::size_t i = 0; i < input.intruders.size(); ++i) {
    const core::IntruderState& b = input.intruders[i];
    Track& tr = track_[i];
    // Another volume than the sphere: the sphere's geometry in T-space (baseline_common.hpp, SurrogateMap), where
    // the intruder's velocities are taken too; the acceleration along e_l is taken back with T^-1. The sphere's
    // map is the identity (x 1 and / 1 are exact: its outputs keep their bytes) with the cone radius R.
    const detail::SurrogateMap m = sphere ? detail::SurrogateMap{.radius_m = R, .scale = 1.0, .horizontal_m = R, .vertical_m = R}
                                          : detail::surrogateAgainst(volume_, b.velocity_mps, speed_max_mps_);
    const CollisionPlane c = collisionPlane(m.to(b.position_m - p_a), m.to(b.velocity_mps - v_a), m.to(v_a));
    const double r = std::max(c.r, detail::kTinyDistance);
    const double lambda_rate = c.v_l / r;
    const double R_i = m.radius_m;

    // Observer: the intruder's acceleration along e_l, sampled from its velocities.
    if (tr.seen) {
      tr.observer.update(measuredDisturbance(c, m.to(tr.previous_velocity_mps), m.to(b.velocity_mps), t_sam_s_),
                         params_.l_1_s, t_sam_s_);
    }
    tr.previous_velocity_mps = b.velocity_mps;

    // Reference: the cone boundary on the side V leans to (sigma = +1 with our e_l).
    const double root = std::sqrt(std::max(r * r - R_i * R_i, kInsideFloor * kInsideFloor * r * r));
    const double ref_rate = std::abs(c.v_r) * R_i / (r * root);
    if (tr.seen) {
      const double raw = (ref_rate - tr.previous_ref_rate_rad_s) / t_sam_s_;
      tr.ref_accel_rad_s2 = filter * tr.ref_accel_rad_s2 + (1.0 - filter) * raw;
    }
    tr.previous_ref_rate_rad_s = ref_rate;
    tr.seen = true;

    // Active from a conflict within the lookahead until the range opens.
    const double miss = c.speed > detail::kTinySpeed ? r * std::abs(c.v_l) / c.speed : r;
    if (c.v_r < 0.0 && miss < R_i && detail::withinLookahead(b.position_m - p_a, b.velocity_mps - v_a, lookahead_s_))
      tr.active = true;
    if (c.v_r >= 0.0) tr.active = false;
    if (!tr.active) continue;

    const double tau = c.speed > detail::kTinySpeed ? -c.v_r * r / (c.speed * c.speed) : 0.0;
    if (controlled < 0 || tau < controlled_tau) {
      controlled = static_cast<int>(i);
      controlled_tau = tau;
      const double s = lambda_rate - ref_rate;
      u = tr.observer.d_hat_mps2 - 2.0 * c.v_r * lambda_rate - r * tr.ref_accel_rad_s2 +
          r * (params_.k1_1_s * s + params_.k2 * powSign(s, params_.alpha));
      u = std::clamp(u, -a_max_mps2_, a_max_mps2_);
      e_l_controlled = m.from(c.e_l);
    }
  }

  if (controlled < 0) return detail::followPlan(plan_, input.t_s, t_sam_s_, input, params_.return_gain_1_s, nullptr);

  // The ownship acceleration u e_l, projected normal to its velocity through the air (what it turns), as heading
  // and elevation rates at constant speed.
  const Vec3& v_air = input.airVelocity();
  const double speed = v_air.norm();
  const double gamma = headingOf(v_air);
  const double theta = elevationOf(v_air);
  const Vec3 e_v = velocityFrom(1.0, gamma, theta);
  const Vec3 a_cmd = u * e_l_controlled;
  const Vec3 a_perp = a_cmd - a_cmd.dot(e_v) * e_v;
  const Vec3 e_up(-std::sin(theta) * std::cos(gamma), -std::sin(theta) * std::sin(gamma), std::cos(theta));
  const double v_h = std::max(speed * std::cos(theta), detail::kTinySpeed);
  const double heading_rate = a_perp.dot(detail::leftOf(gamma)) / v_h;
  const double elevation_rate = a_perp.dot(e_up) / std::max(speed, detail::kTinySpeed);

  core::StrategyOutput out;
  out.heading_rad = wrapAngle(gamma + heading_rate * t_sam_s_);
  out.elevation_rad = theta + elevation_rate * t_sam_s_;
  out.speed_mps = speed;
  out.phase = core::Phase::kAvoiding;
  out.mode = std::abs(elevation_rate) < 1e-12 ? core::Mode::kHorizontal : core::Mode::kCombined;
  out.conflict = true;
  out.plan_time_s = input.t_s;
  return out;
}

}  // namespace deconflict::strategies

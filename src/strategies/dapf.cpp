// DAPF, reconstructed (docs/baselines.md section 3): the paper's gains on the dynamic potential field of Ge and Cui (2002),
// which acts on relative position and relative velocity. Heading (rate limited by w_max) and speed.
#include "baseline_common.hpp"

#include <algorithm>
#include <cmath>

namespace deconflict::strategies {

DapfParams DapfParams::fromContext(const StrategyContext& context) {
  DapfParams p;
  detail::ParamReader r(context, "dapf");
  r.readNonNegative("k_p_att", p.k_p_att);
  r.readNonNegative("k_v_att", p.k_v_att);
  r.readNonNegative("k_p_rep", p.k_p_rep);
  r.readNonNegative("k_v_rep", p.k_v_rep);
  r.readNonNegative("k_damp", p.k_damp);
  r.readPositive("k_v", p.k_v);
  r.readPositive("k_a", p.k_a);
  r.readPositive("w_max_rad_s", p.w_max_rad_s);
  r.readPositive("rho_0_m", p.rho_0_m);
  r.readNonNegative("a_max_mps2", p.a_max_mps2);
  r.readPositive("min_clearance_m", p.min_clearance_m);
  r.readNonNegative("return_gain_1_s", p.return_gain_1_s);
  r.finish();
  return p;
}

ParameterList DapfParams::list() const {
  return {{"k_p_att", k_p_att}, {"k_v_att", k_v_att}, {"k_p_rep", k_p_rep},
          {"k_v_rep", k_v_rep}, {"k_damp", k_damp},   {"k_v", k_v},
          {"k_a", k_a},         {"w_max_rad_s", w_max_rad_s}, {"rho_0_m", rho_0_m},
          {"a_max_mps2", a_max_mps2}, {"min_clearance_m", min_clearance_m}, {"return_gain_1_s", return_gain_1_s}};
}

Vec3 dapfRepulsion(const DapfParams& p, double r_safe_m, double a_max_mps2, const Vec3& own_position_m,
                   const Vec3& own_velocity_mps, const core::IntruderState& intruder) noexcept {
  const Vec3 los = intruder.position_m - own_position_m;
  const double dist = los.norm();
  if (dist <= detail::kTinyDistance) return Vec3::Zero();  // coincident: no direction to push along
  const Vec3 n_ro = los / dist;
  const Vec3 v_rel = own_velocity_mps - intruder.velocity_mps;  // ownship relative to the intruder
  const double v_ro = v_rel.dot(n_ro);                          // approach speed
  const double rho = dist - r_safe_m;
  if (!(v_ro > 0.0) || rho >= p.rho_0_m) return Vec3::Zero();
  const double rho_m = v_ro * v_ro / (2.0 * a_max_mps2);
  // rho - rho_m <= 0: braking can no longer stop the approach; the field is floored instead of singular.
  const double gap = std::max(rho - rho_m, p.min_clearance_m);
  const double rho_c = std::max(rho, p.min_clearance_m);
  const Vec3 across = v_rel - v_ro * n_ro;
  const double v_perp = across.norm();
  Vec3 f = -(p.k_p_rep + p.k_v_rep * v_ro) / (gap * gap) * n_ro;
  // The second term pushes along the ownship's own drift across the LOS (away from the intruder's side).
  if (v_perp > detail::kTinySpeed) f += p.k_v_rep * v_ro * v_perp / (rho_c * gap * gap) * (across / v_perp);
  return f;
}

DapfStrategy::DapfStrategy(const StrategyContext& context)
    : params_(DapfParams::fromContext(context)),
      plan_(context.plan),
      limits_(context.limits),
      r_safe_m_(context.guidance.avoidance.r_safe_m),
      t_sam_s_(context.guidance.t_sam_s),
      a_max_mps2_(params_.a_max_mps2 > 0.0 ? params_.a_max_mps2 : context.limits.acceleration_max_mps2),
      lookahead_s_(context.guidance.avoidance.lookahead_s),
      max_intruders_(context.max_intruders),
      volume_(detail::strategyVolume(context, 1.0)) {
  params_.a_max_mps2 = a_max_mps2_;  // params() reports the value in use
}

core::StrategyOutput DapfStrategy::decide(const core::StrategyInput& input) {
  detail::checkInput("DapfStrategy::decide", input, max_intruders_);
  const Vec3& p = input.own.position_m;
  const Vec3& v = input.own.velocity_mps;

  Vec3 f_rep = Vec3::Zero();
  bool active = false;
  for (const core::IntruderState& b : input.intruders) {
    if (!detail::withinLookahead(b.position_m - p, b.velocity_mps - v, lookahead_s_)) continue;  // not yet a conflict
    // Another volume than the sphere: the field of the sphere in T-space (baseline_common.hpp, SurrogateMap), its
    // force taken back with T^-1 as an acceleration is.
    Vec3 f;
    if (volume_.kind == core::VolumeKind::kSphere) {
      f = dapfRepulsion(params_, r_safe_m_, a_max_mps2_, p, v, b);
    } else {
      const detail::SurrogateMap m = detail::surrogateAgainst(volume_, b.velocity_mps, limits_.speed_max_mps);
      core::IntruderState b_t = b;
      b_t.position_m = m.to(b.position_m);
      b_t.velocity_mps = m.to(b.velocity_mps);
      f = m.from(dapfRepulsion(params_, m.radius_m, a_max_mps2_, m.to(p), m.to(v), b_t));
    }
    if (f.squaredNorm() > 0.0) active = true;
    f_rep += f;
  }
  const Vec3 previous = has_previous_ ? previous_velocity_mps_ : v;
  previous_velocity_mps_ = v;
  has_previous_ = true;

  // Outside every influence zone the field's attraction alone cannot even fly the planned turn (it would need a
  // lateral force of k_a V gamma_dot, about 27 for case 7), so the shared plan tracker flies the plan there.
  if (!active) return detail::followPlan(plan_, input.t_s, t_sam_s_, input, params_.return_gain_1_s, &limits_);

  const core::PlanSample goal = plan_.at(input.t_s);
  const Vec3 to_next = plan_.at(input.t_s + t_sam_s_).position_m - p;
  const Vec3 v_goal = to_next.norm() > detail::kTinyDistance ? Vec3(plan_.speed() * to_next.normalized())
                                                              : goal.velocity_mps;
  const Vec3 f_att = params_.k_p_att * (goal.position_m - p) + params_.k_v_att * (v_goal - v);
  const Vec3 f_damp = -params_.k_damp * (v - previous) / t_sam_s_;
  const Vec3 f = f_att + f_rep + f_damp;

  // The force turns and speeds up the airframe's velocity through the air; the field is over the ground.
  const Vec3& v_air = input.airVelocity();
  const double speed = std::max(v_air.norm(), detail::kTinySpeed);
  const double gamma = headingOf(v_air);
  const Vec3 e_v = v_air.norm() > detail::kTinySpeed ? Vec3(v_air / speed) : horizontalUnit(gamma);
  const double w = std::clamp(f.dot(detail::leftOf(gamma)) / (params_.k_a * speed), -params_.w_max_rad_s,
                              params_.w_max_rad_s);
  core::StrategyOutput out;
  out.heading_rad = wrapAngle(gamma + w * t_sam_s_);
  out.elevation_rad = elevationOf(v_air);  // a horizontal method: the elevation is kept
  out.speed_mps = detail::clampSpeed(v_air.norm() + f.dot(e_v) / params_.k_v, limits_);
  out.phase = core::Phase::kAvoiding;
  out.mode = core::Mode::kHorizontal;
  out.conflict = true;
  out.plan_time_s = input.t_s;
  return out;
}

}  // namespace deconflict::strategies

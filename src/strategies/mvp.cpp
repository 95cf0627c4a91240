// MVP, published (BlueSky, MIT): our own code of the algorithm of bluesky/traffic/asas/mvp.py, against the
// safety sphere. Detection: closest approach within the look-ahead and inside r_safe (3-D), or already inside.
// Resolution: horizontal displacement at the horizontal closest approach pushed out to R_m = 1.05 r_safe
// (BlueSky's resolution margin), optional vertical term; the ownship subtracts the sum of its pairs' changes.
#include "baseline_common.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace deconflict::strategies {

namespace {
// |t_cpa| and t_solV below this (s) are floored: the formulas divide by them, BlueSky does not guard. 1e-2 s is
// far below t_sam; the resulting large change is then limited by the speed and turn-rate limits.
constexpr double kMinTime = 1e-2;
constexpr double kHeadOnGuard = 10.0;  // m, BlueSky's horizontal miss below which the LOS normal is used

// Time of first entry into the sphere of radius r (relative position d, velocity v), or -1 if never.
double entryTime(const Vec3& d, const Vec3& v, double r) noexcept {
  const double a = v.squaredNorm();
  if (a <= detail::kTinySpeed * detail::kTinySpeed) return -1.0;
  const double b = 2.0 * d.dot(v);
  const double c = d.squaredNorm() - r * r;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return -1.0;
  const double t = (-b - std::sqrt(disc)) / (2.0 * a);
  return t >= 0.0 ? t : (c <= 0.0 ? 0.0 : -1.0);
}
}  // namespace

MvpParams MvpParams::fromContext(const StrategyContext& context) {
  MvpParams p;
  detail::ParamReader r(context, "mvp");
  r.readPositive("resolution_factor", p.resolution_factor);
  r.readPositive("lookahead_s", p.lookahead_s);
  // Its detection horizon, bounded by avoidance.lookahead_s (0: unlimited); params() reports the bound in use.
  p.lookahead_s = detail::boundedHorizon(p.lookahead_s, context.guidance.avoidance.lookahead_s);
  r.readFlag("heading_only", p.heading_only);
  r.readFlag("horizontal_only", p.horizontal_only);
  r.readNonNegative("return_gain_1_s", p.return_gain_1_s);
  r.finish();
  return p;
}

ParameterList MvpParams::list() const {
  return {{"resolution_factor", resolution_factor}, {"lookahead_s", lookahead_s}, {"heading_only", heading_only},
          {"horizontal_only", horizontal_only},     {"return_gain_1_s", return_gain_1_s}};
}

namespace {
// BlueSky's resolution of one pair with the protected zone's radius `pz` and half-height `hpz` (its rpz and hpz,
// each the detection zone's times resolution_factor) and the time the pair would enter the detection zone
// (`t_los_raw`, -1 if never; the vertical term's).
Vec3 resolve(const MvpParams& p, double pz, double hpz, double t_los_raw, const Vec3& drel, const Vec3& vrel,
             const core::OwnshipState& own) noexcept {
  Vec3 dv = Vec3::Zero();

  // Horizontal, as BlueSky: horizontal closest approach and horizontal distances.
  const double vh_sq = vrel.x() * vrel.x() + vrel.y() * vrel.y();
  const double dist = std::hypot(drel.x(), drel.y());
  const double t_cpa = vh_sq > detail::kTinySpeed * detail::kTinySpeed
                           ? -(drel.x() * vrel.x() + drel.y() * vrel.y()) / vh_sq
                           : -drel.dot(vrel) / std::max(vrel.squaredNorm(), detail::kTinySpeed * detail::kTinySpeed);
  const double abs_t = std::max(std::abs(t_cpa), kMinTime);
  double dcpa_x = drel.x() + vrel.x() * t_cpa;
  double dcpa_y = drel.y() + vrel.y() * t_cpa;
  double d_h = std::hypot(dcpa_x, dcpa_y);
  const double i_h = pz - d_h;
  if (d_h <= kHeadOnGuard) {
    // Head-on guard: 10 m perpendicular to the LOS (to its right; the ownship, subtracting, moves left).
    d_h = kHeadOnGuard;
    if (dist > detail::kTinyDistance) {
      dcpa_x = drel.y() / dist * d_h;
      dcpa_y = -drel.x() / dist * d_h;
    } else {  // vertically stacked: perpendicular to the ownship's track instead
      const double g = headingOf(own.velocity_mps);
      dcpa_x = std::sin(g) * d_h;
      dcpa_y = -std::cos(g) * d_h;
    }
  }
  if (pz < dist && d_h < dist) {
    const double erratum = std::cos(std::asin(pz / dist) - std::asin(d_h / dist));
    dv.x() = (pz / erratum - d_h) * dcpa_x / (abs_t * d_h);
    dv.y() = (pz / erratum - d_h) * dcpa_y / (abs_t * d_h);
  } else {
    dv.x() = i_h * dcpa_x / (abs_t * d_h);
    dv.y() = i_h * dcpa_y / (abs_t * d_h);
  }

  if (!p.horizontal_only) {
    // Vertical, as BlueSky.
    const double t_los = std::max(t_los_raw >= 0.0 ? t_los_raw : abs_t, kMinTime);
    double i_v = hpz;
    double t_sol_v = t_los;
    if (std::abs(vrel.z()) > 0.0) t_sol_v = std::abs(drel.z() / vrel.z());
    else i_v = hpz - std::abs(drel.z());
    if (t_sol_v > p.lookahead_s) {
      t_sol_v = t_los;
      i_v = hpz;
    }
    t_sol_v = std::max(t_sol_v, kMinTime);
    dv.z() = std::abs(vrel.z()) > 0.0 ? (i_v / t_sol_v) * (-vrel.z() / std::abs(vrel.z())) : i_v / t_sol_v;
  }
  return dv;
}
}  // namespace

Vec3 mvpResolution(const MvpParams& p, double r_safe_m, const core::OwnshipState& own,
                   const core::IntruderState& intruder) noexcept {
  const double pz = r_safe_m * p.resolution_factor;
  const Vec3 drel = intruder.position_m - own.position_m;
  const Vec3 vrel = intruder.velocity_mps - own.velocity_mps;
  // The sphere's vertical zone is its radius; the vertical term's entry time is the sphere's.
  return resolve(p, pz, pz, p.horizontal_only ? -1.0 : entryTime(drel, vrel, r_safe_m), drel, vrel, own);
}

Vec3 mvpResolution(const MvpParams& p, const core::WellClearVolume& zone, const core::OwnshipState& own,
                   const core::IntruderState& intruder) noexcept {
  const Vec3 drel = intruder.position_m - own.position_m;
  const Vec3 vrel = intruder.velocity_mps - own.velocity_mps;
  const std::optional<double> t_los = zone.entryTime(drel, vrel, std::numeric_limits<double>::infinity());
  return resolve(p, zone.dthr_m * p.resolution_factor, zone.zthr_m * p.resolution_factor, t_los ? *t_los : -1.0,
                 drel, vrel, own);
}

MvpStrategy::MvpStrategy(const StrategyContext& context)
    : params_(MvpParams::fromContext(context)),
      plan_(context.plan),
      limits_(context.limits),
      r_safe_m_(context.guidance.avoidance.r_safe_m),
      t_sam_s_(context.guidance.t_sam_s),
      volume_(detail::strategyVolume(context, 1.0)),
      active_(context.max_intruders, 0) {}

core::StrategyOutput MvpStrategy::decide(const core::StrategyInput& input) {
  detail::checkInput("MvpStrategy::decide", input, active_.size());
  const Vec3& v_a = input.own.velocity_mps;
  Vec3 dv = Vec3::Zero();
  bool any = false;
  bool inside = false;
  for (std::size_t i = 0; i < input.intruders.size(); ++i) {
    const core::IntruderState& b = input.intruders[i];
    const Vec3 drel = b.position_m - input.own.position_m;
    const Vec3 vrel = b.velocity_mps - v_a;
    const double dist = drel.norm();
    const double v_sq = vrel.squaredNorm();
    const double t_cpa = v_sq > detail::kTinySpeed * detail::kTinySpeed ? -drel.dot(vrel) / v_sq : 0.0;
    const double miss = (drel + vrel * std::max(t_cpa, 0.0)).norm();
    // Another volume than the sphere: BlueSky's own zone, a cylinder (baseline_common.hpp, SurrogateMap: the
    // cylinder itself, or the one that holds do365's states), detected by its exact entry time.
    const bool sphere = volume_.kind == core::VolumeKind::kSphere;
    core::WellClearVolume zone;
    if (!sphere) {
      const detail::SurrogateMap m = detail::surrogateAgainst(volume_, b.velocity_mps, limits_.speed_max_mps);
      zone = core::WellClearVolume::cylinder(m.horizontal_m, m.vertical_m);
    }
    const bool in_zone = sphere ? dist < r_safe_m_ : zone.violated(drel, vrel);
    inside = inside || in_zone;
    // State-based detection: a loss of separation ahead within the look-ahead, or one already happening.
    const bool ahead = sphere ? t_cpa > 0.0 && t_cpa <= params_.lookahead_s && miss < r_safe_m_
                              : zone.entryTime(drel, vrel, params_.lookahead_s).has_value();
    if (in_zone || ahead) active_[i] = 1;
    // Resume: past closest approach and out of the zone.
    if (active_[i] != 0 && t_cpa < 0.0 && !in_zone) active_[i] = 0;
    if (active_[i] == 0) continue;
    any = true;
    dv += sphere ? mvpResolution(params_, r_safe_m_, input.own, b) : mvpResolution(params_, zone, input.own, b);
  }
  if (!any) return detail::followPlan(plan_, input.t_s, t_sam_s_, input, params_.return_gain_1_s, &limits_);

  // The resolution changes the velocity the airframe flies (through the air); the geometry above is over the ground.
  const Vec3& v_air = input.airVelocity();
  const Vec3 v_new = v_air - dv;
  core::StrategyOutput out;
  out.heading_rad = std::hypot(v_new.x(), v_new.y()) > detail::kTinySpeed ? headingOf(v_new) : headingOf(v_air);
  if (params_.heading_only) {
    out.speed_mps = v_air.norm();
    out.elevation_rad = elevationOf(v_air);
  } else {
    out.speed_mps = detail::clampSpeed(v_new.norm(), limits_);
    out.elevation_rad = elevationOf(v_new);
  }
  out.phase = core::Phase::kAvoiding;
  out.mode = params_.horizontal_only ? core::Mode::kHorizontal : core::Mode::kCombined;
  out.status = inside ? core::Status::kInside : core::Status::kOk;
  out.conflict = true;
  out.plan_time_s = input.t_s;
  return out;
}

}  // namespace deconflict::strategies

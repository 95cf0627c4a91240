#pragma once
// The joint cone margin of a candidate ownship velocity against the constrained intruders of one ES decision,
// and their predicted miss (private to src/core; docs/design.md sections 4.1-4.5).
//
// The joint margin F(V_a) = max_i coneMargin(R_i, V_b,i - V_a, A_t) is positive while some constrained intruder
// would pass inside A_t and zero at exact tangency; the manoeuvre solvers scan it over an ownship angle with
// root_scan.hpp. Its evaluation and the predicted miss are the innermost loops of a decision, so they are inline
// here; the rest is in joint_margin.cpp.
#include <deconflict/core/avoidance.hpp>

#include "root_scan.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

namespace deconflict::core::internal {

// How the scans of the joint margin over a manoeuvre angle accept a tangency and stop; steps in radians of the
// manoeuvre.
inline constexpr RootScanLimits kTangencyScan{
    // A clear point whose cone margin is within this of 0 is the tangency: a few ulps of a cosine near 1. It moves
    // the relative path by about range^2 / A_t times this: 1e-10 m at 10 km, 1e-6 m at 1000 km.
    .window = 5e-16,
    // 1e-13 rad moves a relative path by < 1e-9 m at 10 km while the ownship turns V_ab by no more than it turns
    // itself; where it turns it by far more (an intruder flying almost as the command does), the samples ask for
    // a finer resolution (kMissResolution_m).
    .tolerance = 1e-13,
    .max_root_step = degToRad(30.0),
    .max_short_steps = 3,
    .max_refinement_steps = 200,
    .max_polish_steps = 8,
};

// How far from the tangency, in miss distance, the scans' refinement may stop. Near a command that flies almost as
// an intruder does, |V_ab| is far below |V_a|: one radian of the manoeuvre turns V_ab's direction by up to
// |dV_a/dx| / |V_ab| rad, and the limits' 1e-13 rad can then move the miss by micrometres (3735 m of range at
// 0.01 m/s of V_ab against 289 m/s of ownship: 1e-5 m; docs/reliability.md finding 7). Each sample of
// Constrained::evaluate gives the step in its x that moves the binding miss by at most this; ordinary geometry
// needs more than |R| |V_a| / |V_ab| = 1e6 m before it is finer than the limits' tolerance.
inline constexpr double kMissResolution_m = 1e-7;

// Beyond this distance flown to a closest approach (tau |V_a|), a few ulps of the ownship velocity move the miss by
// more than 1e-8 m, and the scan's rational V_a(u) and the command (angles flown at the current speed) differ by
// such ulps: there the tangency is refined again in the command's own form (polishRoot).
inline constexpr double kFarApproach_m = 1e7;

// Predicted miss of one intruder with the ownship at p_a flying v_a: the closest-approach distance when the
// pair closes, the current range otherwise.
inline double predictedMiss(const Vec3& p_a, const Vec3& v_a, const IntruderState& b) noexcept {
  const Vec3 r = b.position_m - p_a;
  const ClosestApproach ca = closestApproach(r, b.velocity_mps - v_a);
  return ca.approach == Approach::kClosing ? ca.miss_m : r.norm();
}

// d(margin)/dx times |V_ab|^3 for a cone of axis n, where dV_a/dx = dv (so dV_ab/dx = -dv) and v2 = |V_ab|^2:
// d(margin)/dx = [-(dv . n) |V_ab|^2 + (V_ab . n)(V_ab . dv)] / |V_ab|^3.
inline double marginSlopeTimesSpeedCubed(const Vec3& v_ab, double v2, const Vec3& n, const Vec3& dv) noexcept {
  return -dv.dot(n) * v2 + v_ab.dot(n) * v_ab.dot(dv);
}

// The constrained intruders of one decision: the first `count` entries of the priority order, with their
// alert cones precomputed in the assessments.
struct Constrained {
  const OwnshipState& own;
  std::span<const IntruderState> intruders;
  std::span<const IntruderAssessment> cones;
  std::span<const int> order;
  double alert_m;
  // The ownship's speed, heading and elevation, computed once per decision.
  double speed;
  double gamma0;
  double theta0;

  // The joint margin of an ownship velocity V_a(x) (> 0 while some constrained intruder passes inside A_t),
  // with its first two derivatives and a safe step of the scanned angle x.
  //
  // `dv` and `ddv` are dV_a/dx and d2V_a/dx2. `slope` and `curvature` are those of the margin of the intruder
  // that sets the joint margin (the binding one), for the root steps of scanForRoot.
  //
  // The safe step cannot reach the first tangency: the ownship velocity moves at most `rate` m/s per unit of x
  // over the step, so V_ab's direction turns by at most -ln(1 - rate s / |V_ab|) over a step s, and an intruder
  // whose V_ab lies psi < delta inside its cone stays in conflict for s < |V_ab| / rate (1 - exp(-(delta - psi))).
  // The joint margin stays positive while any one intruder does, so the largest such step is safe: no clear gap
  // is stepped over. The caller passes `inv_rate` = 1 / rate; 0 means no safe step.
  //
  // The sample's per_unit is left at 1 (x is the manoeuvre angle itself); a caller that scans another variable
  // sets it to dx / dangle.
  RootScanSample evaluate(const Vec3& v_a, double inv_rate = 0.0, const Vec3& dv = Vec3::Zero(),
                          const Vec3& ddv = Vec3::Zero()) const noexcept {
    RootScanSample e{.value = -std::numeric_limits<double>::infinity(), .safe_step = 0.0, .slope = 0.0, .curvature = 0.0};
    std::size_t binding = 0;
    Vec3 binding_v_ab = Vec3::Zero();
    double binding_inv_v = 0.0;
    for (int i : order) {
      const auto u = static_cast<std::size_t>(i);
      const Vec3 v_ab = intruders[u].velocity_mps - v_a;
      const double v = v_ab.norm();
      const double inv_v = v > 0.0 ? 1.0 / v : 0.0;
      const double cos_psi = v_ab.dot(cones[u].cone_axis) * inv_v;
      const double m = cos_psi - cones[u].cos_delta;
      if (m > e.value) {
        e.value = m;
        binding = u;
        binding_v_ab = v_ab;
        binding_inv_v = inv_v;
      }
      if (m > 0.0 && inv_rate > 0.0) {
        // Lower bounds keep the step safe without acos and exp: gap >= sin(gap) = sin(delta) cos(psi) -
        // cos(delta) sin(psi), and 1 - exp(-x) >= x (1 - x / 2) for x >= 0.
        const double sin_psi = std::sqrt(std::max(0.0, 1.0 - cos_psi * cos_psi));
        const double gap = std::max(0.0, cones[u].sin_delta * cos_psi - cones[u].cos_delta * sin_psi);
        e.safe_step = std::max(e.safe_step, v * inv_rate * gap * (1.0 - 0.5 * gap));
      }
    }
    if (binding_inv_v > 0.0) {
      // The binding margin is f / g - cos(delta) with f = V_ab . n, g = |V_ab|, V_ab' = -dv, V_ab'' = -ddv:
      // m' = f'/g - f g'/g^2 and m'' = f''/g - 2 f' g'/g^2 + f (2 g'^2 - g g'') / g^3, where
      // g' = V_ab . V_ab' / g and g g'' = |V_ab'|^2 + V_ab . V_ab'' - g'^2.
      const Vec3& n = cones[binding].cone_axis;
      const double h = binding_inv_v;  // 1 / g
      const double f = binding_v_ab.dot(n);
      const double g1 = -binding_v_ab.dot(dv) * h;
      const double dv2 = dv.squaredNorm();
      const double gg2 = dv2 - binding_v_ab.dot(ddv) - g1 * g1;
      e.slope = marginSlopeTimesSpeedCubed(binding_v_ab, binding_v_ab.squaredNorm(), n, dv) * (h * h * h);
      e.curvature = (-ddv.dot(n) + (2.0 * dv.dot(n) * g1 + f * (2.0 * g1 * g1 - gg2) * h) * h) * h;
      // V_ab's direction turns by at most |dv| / |V_ab| per unit of x, which moves the miss by |R| times that.
      const double miss_per_x = cones[binding].range_m * std::sqrt(dv2) * h;
      if (miss_per_x > 0.0) e.resolution = kMissResolution_m / miss_per_x;
    }
    return e;
  }

  // Smallest predicted miss (current range for receding ones) over the constrained intruders. The search
  // stops at the first intruder whose miss is at or below `floor`: the caller only needs to know that the
  // smallest miss does not exceed it (the most urgent intruders come first, so this is usually the first).
  double minMiss(const Vec3& v_a, double floor = -1.0) const noexcept {
    double worst = std::numeric_limits<double>::infinity();
    for (int i : order) {
      worst = std::min(worst, predictedMiss(own.position_m, v_a, intruders[static_cast<std::size_t>(i)]));
      if (worst <= floor) break;
    }
    return worst;
  }

  // Whether some constrained intruder's closest approach lies beyond kFarApproach_m of flight at this velocity.
  bool farApproach(const Vec3& v_a) const noexcept;
};

}  // namespace deconflict::core::internal

#pragma once
/// @file geometry.hpp
/// Pairwise geometry of the paper (eqs 1-17, 30-32): closest approach, the alert threshold, exact
/// tangency to the alert sphere, and the conversions from a target relative angle to an ownship angle.
///
/// Conventions: for ownship a and intruder b, R_los = P_b - P_a and V_ab = V_b - V_a (eqs 1, 2).
/// The intruder is a sphere of radius A_t about P_b; the ownship is a point.

#include <deconflict/types.hpp>

namespace deconflict::core {

/// |V_ab|^2 below this (m^2/s^2) means no relative motion: 1 micrometre per second, far below any sensor
/// noise, and far above the round-off of subtracting two ~100 m/s velocities (~1e-14 m/s).
inline constexpr double kMinRelativeSpeedSq = 1e-12;

/// How a pair moves relative to each other at this instant.
enum class Approach {
  kClosing,           ///< tau >= 0: the closest approach lies ahead (or now).
  kReceding,          ///< tau < 0: the closest approach is past.
  kNoRelativeMotion,  ///< |V_ab|^2 < kMinRelativeSpeedSq: the range stays as it is; tau is reported 0.
};

/// Closest approach under constant velocities (eqs 3-4, corrected: R_m = R_los + tau V_ab).
struct ClosestApproach {
  double tau_s = 0.0;    ///< Time to closest approach; 0 with no relative motion.
  Vec3 miss_vector_m;    ///< R_m, orthogonal to V_ab; equals R_los with no relative motion.
  double miss_m = 0.0;   ///< |R_m|.
  Approach approach = Approach::kNoRelativeMotion;
};

/// Closest approach of a pair. Never divides by a vanishing |V_ab|^2. Inputs must be finite (not checked
/// here: this is the innermost hot path, inline so that its callers' loops keep no call; callers check once
/// per decision).
inline ClosestApproach closestApproach(const Vec3& r_los_m, const Vec3& v_ab_mps) noexcept {
  ClosestApproach ca;
  const double v2 = v_ab_mps.squaredNorm();
  if (v2 < kMinRelativeSpeedSq) {  // no relative motion: the range stays as it is
    ca.tau_s = 0.0;
    ca.miss_vector_m = r_los_m;
    ca.miss_m = r_los_m.norm();
    ca.approach = Approach::kNoRelativeMotion;
    return ca;
  }
  ca.tau_s = -r_los_m.dot(v_ab_mps) / v2;
  ca.miss_vector_m = r_los_m + ca.tau_s * v_ab_mps;
  ca.miss_m = ca.miss_vector_m.norm();
  ca.approach = ca.tau_s >= 0.0 ? Approach::kClosing : Approach::kReceding;
  return ca;
}


/// A_t = r_safe (1 + c_r) (eqs 30-31). Throws PreconditionError unless r_safe > 0 and c_r >= 0, finite.
double alertThreshold(double r_safe_m, double c_r);

/// Eq 31: the c_r for which an intruder detected tau_k before closest approach at relative speed
/// |V_ab,max| still leaves r_safe: c_r = sqrt((tau_k |V_ab,max|)^2 / r_safe^2 + 1) - 1.
double crFromEquation31(double tau_k_s, double relative_speed_max_mps, double r_safe_m);

/// Signed cone margin of a relative velocity against the alert sphere:
/// cos(angle between V_ab and n) - cos(delta), n = -R_los/|R_los|, sin(delta) = A_t/|R_los|.
/// > 0: in conflict (closing and miss < A_t); 0: exactly tangent (miss = A_t, closing); < 0: clear.
/// Requires |R_los| > A_t (outside the sphere). With no relative motion it returns -cos(delta).
double coneMargin(const Vec3& r_los_m, const Vec3& v_ab_mps, double alert_m) noexcept;

/// Two candidate angles (the +/- branches of a closed form) and whether they exist.
struct AngleBranches {
  bool feasible = false;  ///< false when the acos/asin argument leaves [-1, 1].
  double plus_rad = 0.0;
  double minus_rad = 0.0;
};

/// Eqs 6, 7, 32 corrected: target relative headings gamma_ab* that make V_ab tangent to the alert sphere
/// with the relative elevation theta_ab kept: gamma_n +/- acos((cos(delta) - n_z sin(theta_ab)) /
/// (|n_h| cos(theta_ab))). Exact when theta_ab is kept; a starting point otherwise.
AngleBranches relativeHeadingTargets(const Vec3& r_los_m, const Vec3& v_ab_mps, double alert_m) noexcept;

/// Eqs 8, 9, 33 corrected: target relative elevations with the relative heading kept:
/// atan2(q, p) +/- acos(cos(delta) / sqrt(p^2 + q^2)), p = n_h . u(gamma_ab), q = n_z.
AngleBranches relativeElevationTargets(const Vec3& r_los_m, const Vec3& v_ab_mps, double alert_m) noexcept;

/// Result of converting a target relative angle into an ownship angle.
struct AngleSolution {
  bool feasible = false;
  double angle_rad = 0.0;         ///< The ownship heading or elevation.
  double closing_speed_mps = 0.0; ///< Component of the new V_ab along the target direction (> 0 when feasible).
};

/// Eqs 13, 14, 37 corrected: ownship heading gamma_a* (elevation and speeds kept) whose V_ab has horizontal
/// heading gamma_ab*. Both branches gamma_ab* + asin(s) and gamma_ab* + pi - asin(s), s = (c_b/c_a)
/// sin(gamma_b - gamma_ab*); keeps those with positive closing speed k, then the one nearest the current
/// heading. Infeasible when |s| > 1, c_a = 0, or no branch closes.
AngleSolution ownshipHeadingForRelativeHeading(const Vec3& v_a_mps, const Vec3& v_b_mps,
                                               double relative_heading_rad) noexcept;

/// Eqs 15-17 corrected: ownship elevation theta_a* in [-dive_max, climb_max] (heading and speed kept) whose
/// V_ab has elevation theta_ab*. Solves the un-squared condition by a scan and a bracketed root; picks the
/// root nearest the current elevation. Infeasible when no root lies inside the limits.
AngleSolution ownshipElevationForRelativeElevation(const Vec3& v_a_mps, const Vec3& v_b_mps,
                                                   double relative_elevation_rad, double climb_max_rad,
                                                   double dive_max_rad) noexcept;

/// Section 3.1: the minimal rotation of V_ab's direction onto the alert cone,
/// e* = cos(delta) n + sin(delta) w, w the unit part of V_ab orthogonal to n. Exactly head-on (V_ab along n)
/// the tie-break is the horizontal right-turn side of the ownship; with n vertical, +x. Requires
/// |R_los| > A_t.
Vec3 minimalTangentDirection(const Vec3& r_los_m, const Vec3& v_ab_mps, const Vec3& v_a_mps,
                             double alert_m) noexcept;

/// Eqs 18a, 18b as a closed form: V_a* = V_b - k e with |V_a*| = |V_a|,
/// k = V_b.e +/- sqrt((V_b.e)^2 - |V_b|^2 + |V_a|^2), k > 0, the root nearest the current V_a.
struct VelocitySolution {
  bool feasible = false;
  Vec3 velocity_mps = Vec3::Zero();
};
VelocitySolution ownshipVelocityForRelativeDirection(const Vec3& v_a_mps, const Vec3& v_b_mps,
                                                     const Vec3& direction) noexcept;

}  // namespace deconflict::core

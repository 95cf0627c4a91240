#pragma once
// Scan and refine for the first crossing of a scalar function of one variable (private to src/core).
//
// The scan walks x = x0 + side t, t in (0, span], from a point where f(x) > 0 to the first point where
// f(x) <= 0, then refines the crossing inside its bracket. Each sample gives f's value, slope and curvature (a
// quadratic model of f for the root steps) and a safe step: a step along the scan over which the caller knows f
// stays > 0 (0 when it knows none). The ES decision scans the joint cone margin over a manoeuvre angle with it
// (core/joint_margin.hpp); nothing here knows about cones.
//
// A sample that is not finite counts as not crossed: a NaN value never compares <= 0, and a root step from such a
// sample is either not finite or NaN, which the scan treats as no step ahead and the refinement as a step out of
// the bracket.
//
// Header only: the scan runs inside the decision's hot path, and its callers' sample functions must inline into it.
#include <deconflict/core/polynomial.hpp>
#include <deconflict/core/roots.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

namespace deconflict::core::internal {

// f and its first two derivatives at one point x, with a safe step (in x) along the scan.
struct RootScanSample {
  double value;
  double safe_step;
  double slope;
  double curvature;
  // dx per unit of the scale the limits are given in (the ES scans give theirs in radians of the manoeuvre and
  // run in another variable): converts the floor, the longest root step and the tolerance into units of x.
  double per_unit = 1.0;
  // The longest step in x that still resolves the crossing as finely as the caller needs (infinite: the limits'
  // tolerance does). The refinement stops at the shorter of the two, but never below an ulp of x: where one ulp
  // of x moves what the caller cares about by more, the neighbouring values of x are as near as it can get.
  double resolution = std::numeric_limits<double>::infinity();
};

// How a scan accepts a root and when it stops. Steps and tolerances are in the limits' own scale (see per_unit).
struct RootScanLimits {
  // A point with value in [-window, 0] is a root: the crossing found is never on the f > 0 side, and the window
  // absorbs the round-off of f next to it.
  double window;
  // The refinement stops when its bracket, or its last root step, is shorter than this.
  double tolerance;
  // The longest root step the scan takes, so that a model far from the crossing cannot jump over most of the span.
  double max_root_step;
  // How many root steps shorter than the floor the scan takes in a row before it steps by the floor again.
  int max_short_steps;
  std::uintmax_t max_refinement_steps;
  int max_polish_steps;
};

// Steps along t (x = x0 + side t) towards the crossing, from a sample's value m, slope m' and curvature m'': the
// roots of the quadratic model m + m' s + m'' s^2 / 2 = -window / 2, the middle of the window a root may lie in
// (aiming at 0 would let round-off put half the landings on the f > 0 side).
// `nearest` is the root of smallest |s| (Cauchy's method, which converges cubically), `ahead` the smallest
// positive one (for the scan; 0 when there is none). Without real roots both are Newton's step (not finite when
// the slope is 0; the scan then has no step ahead).
struct RootSteps {
  double nearest;
  double ahead;
};
inline RootSteps stepsToRoot(const RootScanSample& e, int side, double window) noexcept {
  const double m = e.value + 0.5 * window;
  const double d1 = side * e.slope;  // df/dt; the curvature is the same in t and x
  const double d2 = e.curvature;
  const double disc = d1 * d1 - 2.0 * d2 * m;
  const double q = d1 + std::copysign(std::sqrt(std::max(0.0, disc)), d1);
  if (disc >= 0.0 && q != 0.0) {
    const double near = -2.0 * m / q;
    const double far = d2 != 0.0 ? -q / d2 : std::numeric_limits<double>::infinity();
    const double ahead = near > 0.0 ? (far > 0.0 ? std::min(near, far) : near) : (far > 0.0 ? far : 0.0);
    return {.nearest = near, .ahead = ahead};
  }
  const double newton = -m / d1;
  return {.nearest = newton, .ahead = newton > 0.0 ? newton : 0.0};
}

// The step below which the refinement of a crossing near x stops, from its latest sample e and the resolution
// asked for at the bracket's f > 0 end (see RootScanSample::resolution). Both count: a sample on the clear side
// may take its resolution from another part of f than the one crossing (the ES scans: the binding intruder there
// is not the one whose cone is being left; docs/reliability.md finding 11).
inline double stopStep(const RootScanSample& e, double resolution_above, double x, const RootScanLimits& limits) noexcept {
  return std::max(std::min({limits.tolerance * e.per_unit, e.resolution, resolution_above}),
                  std::numeric_limits<double>::epsilon() * std::fabs(x));
}

// Refines the crossing inside the bracket t in [a, b], f > 0 at a (whose sample is e_a) and f <= 0 at b = t_b (e_b): root
// steps from the latest point, bisection when a step leaves the bracket or fails to halve the step before the
// last one (f is too flat or too curved there for the model: Numerical Recipes' rtsafe). Returns the clear end
// of the final bracket: value in [-window, 0], or within the tolerance of the crossing.
template <class F>
double refineBracket(const F& f, double x0, int side, double a, const RootScanSample& e_a, double t_b,
                     const RootScanSample& e_b, const RootScanLimits& limits) noexcept {
  double resolution_above = e_a.resolution;
  double b = t_b;
  double p = t_b;
  RootScanSample e_p = e_b;
  double step_before_last = 2.0 * (b - a);  // so that the first two root steps may cross the whole bracket
  double last_step = 2.0 * (b - a);
  for (std::uintmax_t k = 0; k < limits.max_refinement_steps && b - a > stopStep(e_p, resolution_above, x0 + side * b, limits); ++k) {
    double c = p + stepsToRoot(e_p, side, limits.window).nearest;
    if (!(c > a && c < b) || std::fabs(c - p) > 0.5 * std::fabs(step_before_last)) c = 0.5 * (a + b);
    step_before_last = last_step;
    last_step = c - p;
    const RootScanSample e_c = f(x0 + side * c);
    const double step = std::fabs(c - p);
    if (e_c.value <= 0.0) {
      b = c;
      if (e_c.value >= -limits.window || step <= stopStep(e_c, resolution_above, x0 + side * c, limits)) break;
    } else {
      a = c;
      resolution_above = e_c.resolution;
    }
    p = c;
    e_p = e_c;
  }
  return b;
}

// Scans x0 + side t for t in (0, span] until f(x) <= 0, then refines the crossing. `e0` is f(x0), which the
// caller has (its value is > 0, or the first clear point is returned unrefined).
// Steps are the longest of the safe step, the root step ahead (capped at max_root_step) and the floor
// `min_step`, which only matters next to the crossing, where a safe step shrinks; there a root step shorter than
// the floor is taken instead, but at most max_short_steps times in a row, so the scan keeps advancing. The floor
// can step over a clear gap narrower than itself, and a root step longer than the safe step over a clear gap that
// begins inside it: the crossing found is then a later one, never a point with f > 0.
// Returns a point with value in [-window, 0], or within the tolerance of a crossing; nothing when f stays > 0
// (or not finite) over the span.
//
// flatten: every sample of the scan and of its refinement is inlined into this loop. Left to its heuristics, g++ 12
// calls the ES scans' sample function out of line once the refinement is a function of its own, and a decision
// then reads 2-4 % slower (docs/performance.md, "The decision's files").
template <class F>
[[gnu::flatten]] std::optional<double> scanForRoot(const F& f, double x0, const RootScanSample& e0, int side,
                                                   double span, double min_step, const RootScanLimits& limits) noexcept {
  if (!(span > 0.0)) return std::nullopt;
  double t_prev = 0.0;
  RootScanSample e_prev = e0;
  int short_steps = 0;  // root steps shorter than the floor taken in a row
  while (t_prev < span) {
    const double root = stepsToRoot(e_prev, side, limits.window).ahead;
    const double floor = min_step * e_prev.per_unit;
    short_steps = root > 0.0 && root < floor && short_steps < limits.max_short_steps ? short_steps + 1 : 0;
    const double step = short_steps > 0
                            ? std::max(root, e_prev.safe_step)
                            : std::max({floor, e_prev.safe_step, std::min(root, limits.max_root_step * e_prev.per_unit)});
    const double t = std::min(span, t_prev + step);
    const RootScanSample e_t = f(x0 + side * t);
    if (e_t.value <= 0.0) {
      if (e_t.value >= -limits.window || !(e_prev.value > 0.0)) return x0 + side * t;
      return x0 + side * refineBracket(f, x0, side, t_prev, e_prev, t, e_t, limits);
    }
    t_prev = t;
    e_prev = e_t;
  }
  return std::nullopt;
}

// Refines a root found in one form of f again in another (the ES decision: the scan's rational velocity, then the
// velocity the command is flown with): root steps from x until the value is in [-window, 0]. A step below the
// resolution of x moves it by one ulp instead, so where one ulp of x moves f by more than the window, the answer
// is the clear one of the two neighbouring values of x. The two forms differ by round-off, so their roots lie within
// the scan's tolerance of each other: a step that would take the polish farther than twice that from x is heading
// for another crossing (or, where f jumps, for none) and ends it (docs/reliability.md finding 10). Returns the last
// point with f <= 0, or x when none was found within max_polish_steps.
template <class F>
double polishRoot(const F& f, double x, const RootScanLimits& limits) noexcept {
  double clear = std::numeric_limits<double>::quiet_NaN();
  double p = x;
  for (int k = 0; k < limits.max_polish_steps; ++k) {
    const RootScanSample e = f(p);
    if (e.value <= 0.0) {
      clear = p;
      if (e.value >= -limits.window) break;
    }
    const double step = stepsToRoot(e, 1, limits.window).nearest;
    if (!std::isfinite(step) || step == 0.0) break;
    const double next = p + step;
    if (std::fabs(next - x) > 2.0 * limits.tolerance * e.per_unit) break;
    p = next != p ? next : std::nextafter(p, std::copysign(std::numeric_limits<double>::infinity(), step));
  }
  return std::isnan(clear) ? x : clear;
}

// ---- Every real root of a trigonometric polynomial of degree <= 2 (the bands' track quartics) -------------------
// Certified isolation: between two consecutive critical points a function is monotone, so each of its roots lies
// alone in one such piece where the ends differ in sign, and nothing can be missed there; each is then refined by
// Illinois (core::rootsOfMonotonePieces, core/polynomial.hpp) to a bracket of a few ulps. The critical points are the
// roots of the derivative, a trigonometric polynomial of degree <= 2 too, i.e. a polynomial of degree 4 in
// z = e^{i x} whose roots on the unit circle are wanted: the eigenvalues of its companion matrix, all of them taken
// as piece ends, on the circle or not (a point that is not a critical point only splits a monotone piece in two).
// A root at a critical point itself (a tangency, a double root) is found when the value there is exactly 0, and
// otherwise lies within the round-off of that critical point: where f's extremum is within round-off of 0, a root
// pair closer than that is a touching point the callers merge. Real polynomials are not solved here: their one
// isolator is core/polynomial.hpp's (Bernstein form; realRootsIn with an accurate evaluator, as the bands' speed
// quartic uses it), and polynomialRoots below serves the trigonometric form alone.

// The roots of c[0] + c[1] z + ... + c[4] z^4 (complex coefficients): the eigenvalues of its companion matrix, the
// trailing coefficients that are exactly 0 and the leading ones below 1e-14 of the largest dropped first (a root
// dropped from the top is beyond 1e13 times the others: outside every range the callers look in). Fixed-size
// matrices: no allocation. Returns how many roots it wrote.
inline std::size_t polynomialRoots(std::array<std::complex<double>, 5> c, std::array<std::complex<double>, 4>& roots) noexcept {
  double largest = 0.0;
  for (const std::complex<double>& x : c) largest = std::max(largest, std::abs(x));
  if (!(largest > 0.0) || !std::isfinite(largest)) return 0;
  int hi = 4;
  while (hi > 0 && std::abs(c[static_cast<std::size_t>(hi)]) <= 1e-14 * largest) --hi;
  std::size_t n = 0;
  int lo = 0;
  while (lo < hi && c[static_cast<std::size_t>(lo)] == 0.0) {
    roots[n++] = 0.0;
    ++lo;
  }
  const int degree = hi - lo;
  if (degree <= 0) return n;
  if (degree == 1) {
    roots[n++] = -c[static_cast<std::size_t>(lo)] / c[static_cast<std::size_t>(hi)];
    return n;
  }
  Eigen::Matrix4cd companion = Eigen::Matrix4cd::Zero();
  for (int k = 0; k < degree; ++k) {
    companion(0, k) = -c[static_cast<std::size_t>(hi - 1 - k)] / c[static_cast<std::size_t>(hi)];
    if (k + 1 < degree) companion(k + 1, k) = 1.0;
  }
  // The unused rows and columns of a smaller degree are a zero block: its eigenvalues 0 are not roots.
  Eigen::ComplexEigenSolver<Eigen::Matrix4cd> solver;
  if (degree == 4) {
    solver.compute(companion, false);
    for (int k = 0; k < 4; ++k) roots[n++] = solver.eigenvalues()[k];
    return n;
  }
  Eigen::ComplexEigenSolver<Eigen::Matrix3cd> small;
  small.compute(companion.topLeftCorner<3, 3>(), false);
  if (degree == 3) {
    for (int k = 0; k < 3; ++k) roots[n++] = small.eigenvalues()[k];
    return n;
  }
  // degree 2: the stable formula.
  const std::complex<double> a = c[static_cast<std::size_t>(hi)], b = c[static_cast<std::size_t>(hi - 1)],
                             cc = c[static_cast<std::size_t>(lo)];
  const std::complex<double> disc = std::sqrt(b * b - 4.0 * a * cc);
  const std::complex<double> q = -0.5 * (std::real(std::conj(b) * disc) >= 0.0 ? b + disc : b - disc);
  roots[n++] = q / a;
  if (q != 0.0) roots[n++] = cc / q;
  return n;
}

// Sorts x[0, n) in place (insertion: n <= 6; std::sort here trips g++ 12's -Warray-bounds).
inline void sortFew(std::array<double, 6>& x, std::size_t n) noexcept {
  for (std::size_t i = 1; i < n && i < x.size(); ++i)
    for (std::size_t j = i; j > 0 && x[j] < x[j - 1]; --j) std::swap(x[j], x[j - 1]);
}

// f(x) = a0 + a1 cos x + b1 sin x + a2 cos 2x + b2 sin 2x.
struct TrigQuadratic {
  double a0 = 0.0, a1 = 0.0, b1 = 0.0, a2 = 0.0, b2 = 0.0;
  double operator()(double x) const noexcept {
    return a0 + a1 * std::cos(x) + b1 * std::sin(x) + a2 * std::cos(2.0 * x) + b2 * std::sin(2.0 * x);
  }
  TrigQuadratic derivative() const noexcept { return {0.0, b1, -a1, 2.0 * b2, -2.0 * a2}; }
  // z^2 f with cos kx = (z^k + z^-k) / 2, sin kx = (z^k - z^-k) / 2i: its roots on the unit circle are f's.
  std::array<std::complex<double>, 5> polynomial() const noexcept {
    using C = std::complex<double>;
    return {C(a2, b2) * 0.5, C(a1, b1) * 0.5, C(a0, 0.0), C(a1, -b1) * 0.5, C(a2, -b2) * 0.5};
  }
};
// (A + B cos x + C sin x)^2 as a TrigQuadratic.
inline TrigQuadratic squareOfTrigLinear(double a, double b, double c) noexcept {
  return {a * a + 0.5 * (b * b + c * c), 2.0 * a * b, 2.0 * a * c, 0.5 * (b * b - c * c), b * c};
}
inline TrigQuadratic operator+(const TrigQuadratic& p, const TrigQuadratic& q) noexcept {
  return {p.a0 + q.a0, p.a1 + q.a1, p.b1 + q.b1, p.a2 + q.a2, p.b2 + q.b2};
}
inline TrigQuadratic operator*(double k, const TrigQuadratic& p) noexcept { return {k * p.a0, k * p.a1, k * p.b1, k * p.a2, k * p.b2}; }

// Every root of f in [-pi, pi] (once each; -pi and pi are both looked at), in increasing order. The critical points
// come from f's coefficients; the pieces' signs and the refinement from `exact`, the same function evaluated as
// accurately as the caller can (near a double root a root moves by the error of f over f', and coefficients summed
// from large terms lose more than a direct evaluation).
template <class Exact, class Add>
void trigQuadraticRoots(const TrigQuadratic& f, const Exact& exact, Add&& add) {
  constexpr double kPi = 3.14159265358979323846;
  std::array<double, 6> x{};
  std::array<double, 6> fx{};
  std::size_t n = 0;
  x[n++] = -kPi;
  std::array<std::complex<double>, 4> z{};
  const std::size_t critical = polynomialRoots(f.derivative().polynomial(), z);
  for (std::size_t k = 0; k < critical; ++k)
    if (z[k] != 0.0) x[n++] = std::arg(z[k]);  // in [-pi, pi]
  x[n++] = kPi;
  sortFew(x, n);
  for (std::size_t k = 0; k < n; ++k) fx[k] = exact(x[k]);
  rootsOfMonotonePieces(exact, x.data(), fx.data(), n, add);
}
template <class Add>
void trigQuadraticRoots(const TrigQuadratic& f, Add&& add) {
  trigQuadraticRoots(f, f, add);
}

}  // namespace deconflict::core::internal

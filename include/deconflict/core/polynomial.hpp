#pragma once
/// @file polynomial.hpp
/// Polynomials of low degree in one variable, of fixed capacity (no allocation), and their real roots: the one real
/// root isolator of the project (Bernstein form, Descartes' rule of signs, de Casteljau halving). Two entry points:
/// - signChangesInUnitInterval: where p changes sign on (0, 1), every decision taken on p's coefficients. es-robust's
///   do365 test between the nodes of its paths (robust/planner.cpp) finds there, on each node interval's relative
///   cubic, the times DO-365's tests switch: the closing test (s_h . v_h, degree 5), the miss-distance test against
///   HMD ((s_h x v_h)^2 - HMD^2 |v_h|^2, degree 8) and the vertical closing test (degree 5).
/// - realRootsIn: every root of p on [lo, hi], the signs and the refinement taken on an evaluator of the same function
///   that the caller has more accurately than p's coefficients (the bands' DO-365 speed quartic, core/bands.cpp).
/// (A trigonometric polynomial's roots are on the unit circle of a complex polynomial: those are found from its
/// companion matrix, src/core/root_scan.hpp's trigQuadraticRoots, the only user of that form.)
///
/// The sign changes are isolated, not scanned for: the polynomial in Bernstein form on [lo, hi] has as many roots
/// there as its coefficients have sign variations, less an even number (Descartes' rule for the Bernstein basis), so
/// an interval whose coefficients all share a sign holds none, and one with a single variation and end values of
/// opposite signs holds exactly one, which the bracketing root finder (core/roots.hpp) then narrows. Any other
/// interval is halved (de Casteljau) until it is `tolerance` wide, when it is reported as a root (roots closer than
/// the tolerance, or a double root that round-off left touching 0). So every sign change is found, however narrow
/// the interval between two of them, unless the polynomial's excursion there is below the round-off of its
/// coefficients (two roots closer than ~1e-7 of the interval; a double root may be reported or not).
///
/// Near a double root the coefficients are not enough: a sliver (two roots a little either side of a minimum that
/// just reaches below 0) can be shallower than their round-off, and a root beside a double one moves by that
/// round-off over the slope there, which is small (the bands' edges came out 1e-8 rad off that way). realRootsIn
/// therefore isolates the critical points instead, the sign changes of p' (simple where p has a double root, so
/// well placed from the coefficients), and decides p's roots on the monotone pieces between them by the caller's
/// evaluator: a sliver is found wherever the evaluator sees p below 0 at its minimum, each root is refined on the
/// evaluator, and a touching point (the evaluator exactly 0 at a critical point) is one root.
#include <deconflict/core/roots.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace deconflict::core {

inline constexpr int kMaxPolynomialDegree = 8;

/// c[0] + c[1] x + ... + c[degree] x^degree; the coefficients above `degree` are 0.
struct Polynomial {
  std::array<double, kMaxPolynomialDegree + 1> c{};
  int degree = 0;
  /// Horner's rule.
  double operator()(double x) const noexcept {
    double y = c[static_cast<std::size_t>(degree)];
    for (int k = degree - 1; k >= 0; --k) y = y * x + c[static_cast<std::size_t>(k)];
    return y;
  }
};

inline Polynomial operator+(const Polynomial& a, const Polynomial& b) noexcept {
  Polynomial r;
  r.degree = a.degree > b.degree ? a.degree : b.degree;
  for (std::size_t k = 0; k <= static_cast<std::size_t>(r.degree); ++k) r.c[k] = a.c[k] + b.c[k];
  return r;
}
inline Polynomial operator-(const Polynomial& a, const Polynomial& b) noexcept {
  Polynomial r;
  r.degree = a.degree > b.degree ? a.degree : b.degree;
  for (std::size_t k = 0; k <= static_cast<std::size_t>(r.degree); ++k) r.c[k] = a.c[k] - b.c[k];
  return r;
}
inline Polynomial operator*(double s, const Polynomial& a) noexcept {
  Polynomial r = a;
  for (double& x : r.c) x *= s;
  return r;
}
/// The product; the degrees must sum to at most kMaxPolynomialDegree (the terms above are dropped).
inline Polynomial operator*(const Polynomial& a, const Polynomial& b) noexcept {
  Polynomial r;
  r.degree = a.degree + b.degree > kMaxPolynomialDegree ? kMaxPolynomialDegree : a.degree + b.degree;
  for (int i = 0; i <= a.degree; ++i) {
    for (int j = 0; j <= b.degree && i + j <= r.degree; ++j) {
      r.c[static_cast<std::size_t>(i + j)] += a.c[static_cast<std::size_t>(i)] * b.c[static_cast<std::size_t>(j)];
    }
  }
  return r;
}

/// p'.
inline Polynomial derivative(const Polynomial& p) noexcept {
  Polynomial r;
  r.degree = p.degree > 0 ? p.degree - 1 : 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(p.degree); ++k) r.c[k] = static_cast<double>(k + 1) * p.c[k + 1];
  return r;
}

/// q(x) = p(lo + (hi - lo) x): p on [lo, hi] as a polynomial on [0, 1] (Taylor shift by lo, then the scaling).
inline Polynomial onInterval(const Polynomial& p, double lo, double hi) noexcept {
  Polynomial q = p;
  const int n = p.degree;
  for (int i = 0; i < n; ++i)
    for (int k = n - 1; k >= i; --k) q.c[static_cast<std::size_t>(k)] += lo * q.c[static_cast<std::size_t>(k + 1)];
  const double w = hi - lo;
  double scale = 1.0;
  for (int k = 0; k <= n; ++k) {
    q.c[static_cast<std::size_t>(k)] *= scale;
    scale *= w;
  }
  return q;
}

namespace polynomial_detail {
// C(i, k) / C(n, k) for every degree n <= kMaxPolynomialDegree and k <= i <= n: the weights of the monomial
// coefficients in the Bernstein ones (bernstein()), tabled once at compile time with the same operations that would
// otherwise run in every conversion (es-robust converts two polynomials per node interval it searches).
struct BernsteinWeights {
  double w[kMaxPolynomialDegree + 1][kMaxPolynomialDegree + 1][kMaxPolynomialDegree + 1]{};
  constexpr BernsteinWeights() {
    for (int n = 0; n <= kMaxPolynomialDegree; ++n) {
      double binom_n[kMaxPolynomialDegree + 1]{};  // C(n, k)
      binom_n[0] = 1.0;
      for (int k = 1; k <= n; ++k) binom_n[k] = binom_n[k - 1] * (n - k + 1) / k;
      for (int i = 0; i <= n; ++i) {
        double binom_i = 1.0;  // C(i, k)
        for (int k = 0; k <= i; ++k) {
          w[n][i][k] = binom_i / binom_n[k];
          binom_i = binom_i * (i - k) / (k + 1);
        }
      }
    }
  }
};
inline constexpr BernsteinWeights kBernsteinWeights{};
}  // namespace polynomial_detail

/// p's coefficients in the Bernstein basis of degree p.degree on [0, 1]: p(x) = sum b_i C(n, i) x^i (1 - x)^(n - i).
/// b_0 = p(0), b_n = p(1), and p lies between the least and the largest b_i on [0, 1].
inline std::array<double, kMaxPolynomialDegree + 1> bernstein(const Polynomial& p) noexcept {
  // b_i = sum_{k <= i} C(i, k) / C(n, k) a_k.
  const int n = p.degree < 0 ? 0 : (p.degree > kMaxPolynomialDegree ? kMaxPolynomialDegree : p.degree);
  const auto& w = polynomial_detail::kBernsteinWeights.w[n];
  std::array<double, kMaxPolynomialDegree + 1> b{};
  for (int i = 0; i <= n; ++i) {
    double sum = 0.0;
    for (int k = 0; k <= i; ++k) sum += w[i][k] * p.c[static_cast<std::size_t>(k)];
    b[static_cast<std::size_t>(i)] = sum;
  }
  return b;
}

/// Whether p > 0 on all of [0, 1] by its Bernstein coefficients (a sufficient test: false may still be positive).
inline bool positiveOnUnitInterval(const std::array<double, kMaxPolynomialDegree + 1>& b, int degree) noexcept {
  for (int i = 0; i <= degree; ++i) {
    if (!(b[static_cast<std::size_t>(i)] > 0.0)) return false;
  }
  return true;
}
/// Whether p >= 0 on all of [0, 1] by its Bernstein coefficients (sufficient, as above).
inline bool nonNegativeOnUnitInterval(const std::array<double, kMaxPolynomialDegree + 1>& b, int degree) noexcept {
  for (int i = 0; i <= degree; ++i) {
    if (!(b[static_cast<std::size_t>(i)] >= 0.0)) return false;
  }
  return true;
}

/// Where p changes sign (or touches 0) in (0, 1), ascending, each to within `tolerance` (> 0) in x: writes at most
/// kMaxPolynomialDegree points into `roots` and returns their count. `b` is bernstein(p). A coefficient that is not
/// finite makes every test fail: such an interval is halved down to the tolerance and reported, never skipped.
/// No allocation.
inline int signChangesInUnitInterval(const Polynomial& p, const std::array<double, kMaxPolynomialDegree + 1>& b,
                                     double tolerance, std::array<double, kMaxPolynomialDegree>& roots) noexcept {
  using Coefficients = std::array<double, kMaxPolynomialDegree + 1>;
  struct Piece {
    double lo, hi;
    Coefficients b;
  };
  constexpr int kStack = 64;  // depth-first, the right half below the left: log2(1 / tolerance) + 1 deep at most
  Piece stack[kStack];
  int top = 0;
  int count = 0;
  const int n = p.degree;
  const std::size_t un = static_cast<std::size_t>(n);
  if (n <= 0) return 0;
  stack[top++] = {0.0, 1.0, b};
  while (top > 0 && count < kMaxPolynomialDegree) {
    const Piece piece = stack[--top];
    int variations = 0;
    double last = 0.0;
    bool finite = true;
    for (std::size_t i = 0; i <= un; ++i) {
      const double v = piece.b[i];
      finite = finite && std::isfinite(v);
      if (v == 0.0) continue;
      if (last != 0.0 && (v > 0.0) != (last > 0.0)) ++variations;
      last = v;
    }
    const double w = piece.hi - piece.lo;
    if (finite && variations == 0) {
      // No sign change inside; a zero at the right end (a halving point) is one (the last end, 1, is a node).
      if (piece.b[un] == 0.0 && piece.hi < 1.0) roots[static_cast<std::size_t>(count++)] = piece.hi;
      continue;
    }
    if (finite && variations == 1 && piece.b[0] != 0.0 && piece.b[un] != 0.0 && (piece.b[0] > 0.0) != (piece.b[un] > 0.0)) {
      // Exactly one root inside: narrowed on p itself.
      const bool neg_lo = piece.b[0] < 0.0;
      const Bracket r = illinois([&](double x) noexcept { return p(x); },
                                 neg_lo ? Bracket{piece.lo, piece.b[0], piece.hi, piece.b[un]}
                                        : Bracket{piece.hi, piece.b[un], piece.lo, piece.b[0]},
                                 [&](const Bracket& q) noexcept { return std::fabs(q.x_pos - q.x_neg) <= tolerance; }, 200);
      // (Illinois ends early on an exact zero, which is then x_pos.)
      roots[static_cast<std::size_t>(count++)] = r.f_pos == 0.0 ? r.x_pos : 0.5 * (r.x_neg + r.x_pos);
      continue;
    }
    if (w <= tolerance || top + 2 > kStack) {
      roots[static_cast<std::size_t>(count++)] = piece.lo + 0.5 * w;
      continue;
    }
    // de Casteljau at the middle: the left half's coefficients are the first of each row, the right half's the last.
    Piece left{piece.lo, piece.lo + 0.5 * w, {}}, right{piece.lo + 0.5 * w, piece.hi, {}};
    Coefficients row = piece.b;
    left.b[0] = row[0];
    right.b[un] = row[un];
    for (std::size_t level = 1; level <= un; ++level) {
      for (std::size_t i = 0; i + level <= un; ++i) row[i] = 0.5 * (row[i] + row[i + 1]);
      left.b[level] = row[0];
      right.b[un - level] = row[un - level];
    }
    stack[top++] = right;
    stack[top++] = left;
  }
  return count;
}

/// The roots of f on [x[0], x[n-1]], f monotone between consecutive points of the ascending x (values fx), handed to
/// `add` in increasing order; a point where f is exactly 0 is a root. Each is narrowed by Illinois to a bracket of a
/// few ulps. (realRootsIn's pieces; src/core/root_scan.hpp's trigonometric quartics use them too.)
template <class F, class Add>
void rootsOfMonotonePieces(const F& f, const double* x, const double* fx, std::size_t n, Add&& add) {
  for (std::size_t i = 0; i < n; ++i) {
    if (fx[i] == 0.0) {
      add(x[i]);
      continue;
    }
    if (i + 1 == n || fx[i + 1] == 0.0 || (fx[i] < 0.0) == (fx[i + 1] < 0.0)) continue;
    Bracket b = fx[i] < 0.0 ? Bracket{x[i], fx[i], x[i + 1], fx[i + 1]} : Bracket{x[i + 1], fx[i + 1], x[i], fx[i]};
    b = illinois(f, b, [](const Bracket& k) {
      return std::fabs(k.x_pos - k.x_neg) <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(std::fabs(k.x_pos), 1.0);
    }, 200);
    add(b.f_pos == 0.0 ? b.x_pos : 0.5 * (b.x_neg + b.x_pos));
  }
}

/// Every root of p in [lo, hi] (lo < hi, finite), in increasing order, handed to `add`; `exact` is the same function
/// as p, evaluated as accurately as the caller can (see the top of this file: near a double root it decides). The
/// critical points are p''s sign changes on (lo, hi) (signChangesInUnitInterval, to a few ulps of the interval); p's
/// roots are then those of the monotone pieces between lo, the critical points and hi, on `exact`. No allocation.
template <class Exact, class Add>
void realRootsIn(const Polynomial& p, double lo, double hi, const Exact& exact, Add&& add) {
  // In x in [0, 1]: a critical point to 8 ulps of 1, far inside any sliver the evaluator can resolve.
  constexpr double kCriticalTolerance = 8.0 * std::numeric_limits<double>::epsilon();
  const Polynomial dq = derivative(onInterval(p, lo, hi));
  std::array<double, kMaxPolynomialDegree> critical;
  const int nc = dq.degree > 0 ? signChangesInUnitInterval(dq, bernstein(dq), kCriticalTolerance, critical) : 0;
  std::array<double, kMaxPolynomialDegree + 2> x{};
  std::array<double, kMaxPolynomialDegree + 2> fx{};
  std::size_t n = 0;
  x[n++] = lo;
  for (int k = 0; k < nc; ++k) {
    const double at = lo + (hi - lo) * critical[static_cast<std::size_t>(k)];
    if (at > x[n - 1] && at < hi) x[n++] = at;  // ascending already; the mapping may round two onto one
  }
  x[n++] = hi;
  for (std::size_t k = 0; k < n; ++k) fx[k] = exact(x[k]);
  rootsOfMonotonePieces(exact, x.data(), fx.data(), n, add);
}
/// The same with p itself as the evaluator.
template <class Add>
void realRootsIn(const Polynomial& p, double lo, double hi, Add&& add) {
  realRootsIn(p, lo, hi, p, add);
}

}  // namespace deconflict::core

#pragma once
/// @file roots.hpp
/// The one bracketing root finder of the flights and predictions: regula falsi with the Illinois modification.
/// Used for the time of a closest approach in the flight engine (the root of the range rate), for the look-ahead of
/// a predicted clearance's minimum (the root of its rate) and for the exact boundary of an es-robust command (the
/// root of its margin). Each caller keeps what it needs from the trial points through `f`'s side effects.
///
/// Illinois converges superlinearly on smooth functions and never leaves the bracket; a trial point that would
/// (round-off at a tiny bracket) is replaced by the midpoint.

#include <cmath>

namespace deconflict::core {

/// A bracket: f(x_neg) < 0 <= f(x_pos), in either order on the line, with the true values at both ends.
struct Bracket {
  double x_neg = 0.0, f_neg = 0.0;
  double x_pos = 0.0, f_pos = 0.0;
};

/// Narrows `b` until done(b) or a trial point where f is exactly 0 (which becomes x_pos), or max_iterations.
template <class F, class Done>
Bracket illinois(F&& f, Bracket b, Done&& done, int max_iterations) {
  // The secant works on the Illinois-scaled values; the bracket keeps the true ones.
  double g_neg = b.f_neg, g_pos = b.f_pos;
  int side = 0;
  for (int it = 0; it < max_iterations && !done(b); ++it) {
    double x = (b.x_neg * g_pos - b.x_pos * g_neg) / (g_pos - g_neg);
    const double lo = b.x_neg < b.x_pos ? b.x_neg : b.x_pos, hi = b.x_neg < b.x_pos ? b.x_pos : b.x_neg;
    if (!(x > lo && x < hi)) x = 0.5 * (b.x_neg + b.x_pos);
    const double fx = f(x);
    if (fx < 0.0) {
      b.x_neg = x;
      b.f_neg = g_neg = fx;
      if (side == -1) g_pos *= 0.5;  // Illinois: halve the stale end
      side = -1;
    } else if (fx > 0.0) {
      b.x_pos = x;
      b.f_pos = g_pos = fx;
      if (side == 1) g_neg *= 0.5;
      side = 1;
    } else {
      b.x_pos = x;
      b.f_pos = 0.0;
      break;
    }
  }
  return b;
}

}  // namespace deconflict::core

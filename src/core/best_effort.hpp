#pragma once
// The best effort of one ES decision when no manoeuvre solver found an exact solution (private to src/core;
// docs/design.md section 4.5: maximise the miss distance), and the pull-back of a best-effort point that clears after all.
#include "manoeuvres.hpp"

namespace deconflict::core::internal {

// The point of the allowed angles with the largest smallest predicted miss: a coarse grid, then a pattern search
// around its best point (ties: the smallest change, found first from the centre). Never feasible.
Candidate bestEffort(const Constrained& c, const AvoidanceParams& p) noexcept;

// The scans can step over a clear gap narrower than their step, so a best-effort point may clear every
// constrained intruder: this pulls it back along the straight path in (heading, elevation) from the current
// angles to the first clear point, which is exactly tangent. `clear` must clear every constrained intruder.
Candidate pullBackToTangency(const Constrained& c, const AvoidanceParams& p, const Candidate& clear) noexcept;

}  // namespace deconflict::core::internal

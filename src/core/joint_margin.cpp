// The parts of the joint margin that run once per answer, not per scan step (core/joint_margin.hpp).
#include "joint_margin.hpp"

namespace deconflict::core {

namespace internal {

// tau |V_a| > kFarApproach_m with tau = -R . V_ab / |V_ab|^2, multiplied out. closestApproach's division and
// square root, on every heading or elevation answer, measured 3 % of a one-intruder decision.
bool Constrained::farApproach(const Vec3& v_a) const noexcept {
  for (int i : order) {
    const IntruderState& b = intruders[static_cast<std::size_t>(i)];
    const Vec3 v_ab = b.velocity_mps - v_a;
    if (-(b.position_m - own.position_m).dot(v_ab) * speed > kFarApproach_m * v_ab.squaredNorm()) return true;
  }
  return false;
}

}  // namespace internal

double predictedMinMiss(const Vec3& own_position_m, const Vec3& own_velocity_mps,
                        std::span<const IntruderState> intruders) noexcept {
  double worst = std::numeric_limits<double>::infinity();
  for (const IntruderState& b : intruders)
    worst = std::min(worst, internal::predictedMiss(own_position_m, own_velocity_mps, b));
  return worst;
}

}  // namespace deconflict::core

// Separation against a volume (include/deconflict/sim/volume_observer.hpp).
#include <deconflict/sim/volume_observer.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace deconflict::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

VolumeObserver::VolumeObserver(const core::WellClearVolume& well_clear, const core::WellClearVolume& nmac,
                               std::size_t intruders)
    : well_clear_volume_(well_clear),
      nmac_volume_(nmac),
      well_clear_(intruders, Least{kInf}),
      nmac_(intruders, Least{kInf}),
      previous_s_(intruders, Vec3::Zero()),
      previous_valid_(intruders, 0) {
  well_clear_volume_.validate();
  nmac_volume_.validate();
}

void VolumeObserver::onNode(const NodeView& node) {
  const Vec3 own_p = node.own->state().position_m;
  const Vec3 own_v = node.own->groundVelocity();
  const double h = node.t_s - previous_t_s_;
  for (std::size_t i = 0; i < well_clear_.size(); ++i) {
    if (!std::isfinite(node.distance_m[i])) {  // absent: nothing measured, no chord across the gap
      previous_valid_[i] = 0;
      continue;
    }
    const core::IntruderState& b = node.intruders[i];
    const Vec3 s = b.position_m - own_p;
    // Case: a chord from the previous node (h > 0), or the first sight with the true relative velocity.
    const bool chord = previous_valid_[i] != 0 && h > 0.0;
    const Vec3 start = chord ? previous_s_[i] : s;
    const Vec3 v = chord ? Vec3((s - previous_s_[i]) / h) : Vec3(b.velocity_mps - own_v);
    const double t0 = chord ? previous_t_s_ : node.t_s;
    const double span = chord ? h : 0.0;
    const core::WellClearVolume::RatioMinimum w = well_clear_volume_.minimumRatio(start, v, span);
    if (w.ratio < well_clear_[i].ratio) well_clear_[i] = {w.ratio, t0 + w.t_s};
    const core::WellClearVolume::RatioMinimum n = nmac_volume_.minimumRatio(start, v, span);
    if (n.ratio < nmac_[i].ratio) nmac_[i] = {n.ratio, t0 + n.t_s};
    previous_s_[i] = s;
    previous_valid_[i] = 1;
  }
  previous_t_s_ = node.t_s;
}

int VolumeObserver::ratioIntruder() const noexcept {
  int best = -1;
  for (std::size_t i = 0; i < well_clear_.size(); ++i)
    if (std::isfinite(well_clear_[i].ratio) && (best < 0 || well_clear_[i].ratio < well_clear_[static_cast<std::size_t>(best)].ratio))
      best = static_cast<int>(i);
  return best;
}

double VolumeObserver::ratio() const noexcept {
  const int i = ratioIntruder();
  return i < 0 ? kInf : well_clear_[static_cast<std::size_t>(i)].ratio;
}

double VolumeObserver::tRatio() const noexcept {
  const int i = ratioIntruder();
  return i < 0 ? 0.0 : well_clear_[static_cast<std::size_t>(i)].t_s;
}

double VolumeObserver::nmacRatio() const noexcept {
  double least = kInf;
  for (const Least& n : nmac_) least = std::min(least, n.ratio);
  return least;
}

}  // namespace deconflict::sim

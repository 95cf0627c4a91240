// Separation against a volume (include/deconflict/sim/volume_observer.hpp).
#include <deconflict/sim/volume_observer.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace deconflict::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void VolumeChord::observe(const core::WellClearVolume& well_clear, const core::WellClearVolume& nmac, double t_s,
                          double previous_t_s, const Vec3& s_m, const Vec3& v_mps) noexcept {
  const double h = t_s - previous_t_s;
  // Case: a chord from the previous node (h > 0), or the first sight with the true relative velocity.
  const bool chord = previous_valid_ && h > 0.0;
  const Vec3 start = chord ? previous_s_ : s_m;
  const Vec3 v = chord ? Vec3((s_m - previous_s_) / h) : v_mps;
  const double t0 = chord ? previous_t_s : t_s;
  const double span = chord ? h : 0.0;
  const core::WellClearVolume::RatioMinimum w = well_clear.minimumRatio(start, v, span);
  if (w.ratio < well_clear_.ratio) well_clear_ = {w.ratio, t0 + w.t_s};
  const core::WellClearVolume::RatioMinimum n = nmac.minimumRatio(start, v, span);
  if (n.ratio < nmac_.ratio) nmac_ = {n.ratio, t0 + n.t_s};
  previous_s_ = s_m;
  previous_valid_ = true;
}

VolumeObserver::VolumeObserver(const core::WellClearVolume& well_clear, const core::WellClearVolume& nmac,
                               std::size_t intruders)
    : well_clear_volume_(well_clear), nmac_volume_(nmac), chords_(intruders) {
  well_clear_volume_.validate();
  nmac_volume_.validate();
}

void VolumeObserver::onNode(const NodeView& node) {
  const Vec3 own_p = node.own->state().position_m;
  const Vec3 own_v = node.own->groundVelocity();
  for (std::size_t i = 0; i < chords_.size(); ++i) {
    if (!std::isfinite(node.distance_m[i])) {  // absent: nothing measured, no chord across the gap
      chords_[i].absent();
      continue;
    }
    const core::IntruderState& b = node.intruders[i];
    chords_[i].observe(well_clear_volume_, nmac_volume_, node.t_s, previous_t_s_, b.position_m - own_p,
                       b.velocity_mps - own_v);
  }
  previous_t_s_ = node.t_s;
}

int VolumeObserver::ratioIntruder() const noexcept {
  int best = -1;
  for (std::size_t i = 0; i < chords_.size(); ++i)
    if (std::isfinite(intruderRatio(i)) && (best < 0 || intruderRatio(i) < intruderRatio(static_cast<std::size_t>(best))))
      best = static_cast<int>(i);
  return best;
}

double VolumeObserver::ratio() const noexcept {
  const int i = ratioIntruder();
  return i < 0 ? kInf : intruderRatio(static_cast<std::size_t>(i));
}

double VolumeObserver::tRatio() const noexcept {
  const int i = ratioIntruder();
  return i < 0 ? 0.0 : intruderTRatio(static_cast<std::size_t>(i));
}

double VolumeObserver::nmacRatio() const noexcept {
  double least = kInf;
  for (const VolumeChord& c : chords_) least = std::min(least, c.nmac().ratio);
  return least;
}

TrafficVolumeObserver::TrafficVolumeObserver(const core::WellClearVolume& well_clear, const core::WellClearVolume& nmac,
                                             std::size_t equipped)
    : well_clear_volume_(well_clear),
      nmac_volume_(nmac),
      equipped_(equipped),
      chords_(equipped < 2 ? 0 : equipped * (equipped - 1) / 2) {
  well_clear_volume_.validate();
  nmac_volume_.validate();
}

void TrafficVolumeObserver::onTrafficNode(const TrafficNodeView& v) {
  if (v.equipped < equipped_) {
    detail::throwPrecondition("TrafficVolumeObserver", "a flight of " + std::to_string(v.equipped) +
                                                           " equipped aircraft, measuring " + std::to_string(equipped_));
  }
  std::size_t k = 0;
  for (std::size_t a = 0; a < equipped_; ++a)
    for (std::size_t b = a + 1; b < equipped_; ++b)
      chords_[k++].observe(well_clear_volume_, nmac_volume_, v.t_s, previous_t_s_, v.position_m[b] - v.position_m[a],
                           v.velocity_mps[b] - v.velocity_mps[a]);
  previous_t_s_ = v.t_s;
}

const VolumeChord& TrafficVolumeObserver::pair(std::size_t a, std::size_t b) const noexcept {
  return chords_[a * equipped_ - a * (a + 1) / 2 + b - a - 1];
}

std::size_t TrafficVolumeObserver::losses() const noexcept {
  std::size_t c = 0;
  for (const VolumeChord& p : chords_) c += p.wellClear().ratio < 1.0 ? 1 : 0;
  return c;
}

std::size_t TrafficVolumeObserver::nmacs() const noexcept {
  std::size_t c = 0;
  for (const VolumeChord& p : chords_) c += p.nmac().ratio < 1.0 ? 1 : 0;
  return c;
}

}  // namespace deconflict::sim

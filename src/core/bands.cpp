// Bands (include/deconflict/core/bands.hpp): the ownship's path for one value of one dimension, the conflict test
// along it, and the edges as the test's own boundary (a scan, then bisection of each change).
#include <deconflict/core/bands.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace deconflict::core {

namespace {

constexpr const char* kValidate = "BandsParams::validate";
constexpr const char* kCompute = "BandsSolver::compute";
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint8_t kRecoveryBit = 1u << kMaxAlertLevels;
// Below this (m) an altitude is the ownship's own: no climb to fly (a micrometre, far below any altimeter).
constexpr double kSameAltitude_m = 1e-6;
// The scan looks this far either side of a closed-form track edge (rad): well above the round-off of the edge's
// closed form (~1e-15 rad) and well below the 1e-6 rad the edges are held to, so an interval between two edges
// narrower than the scan step is still seen, and one narrower than 2e-9 rad is taken as a point.
constexpr double kSeedOffset_rad = 1e-9;

void requirePositive(const std::string& field, double x, bool infinity_allowed = false) {
  if (!(infinity_allowed && x == kInf)) requireFinite(kValidate, field.c_str(), x);
  if (!(x > 0.0)) detail::throwPrecondition(kValidate, field + " = " + detail::str(x) + " must be > 0");
}

double scanStep(const BandsParams& p, BandDimension dim) noexcept {
  switch (dim) {
    case BandDimension::kHorizontalDirection: return p.step_direction_rad;
    case BandDimension::kHorizontalSpeed: return p.step_speed_mps;
    case BandDimension::kVerticalSpeed: return p.step_vertical_speed_mps;
    case BandDimension::kAltitude: return p.step_altitude_m;
  }
  return p.step_altitude_m;
}

// Closed-form track edges of one intruder for one horizontal radius R (cylinder's dthr, DO-365's DMOD and HMD), for
// an instantaneous track change at horizontal speed g: where the relative line s + w t is tangent to the circle of
// R (the miss distance is R: w along one of the two tangent directions e of the cone about -s, so the ownship's
// horizontal velocity u = v_b - lambda e with |u| = g, a quadratic in lambda), and where the relative position at
// the horizon T is on it (|s + w T| = R: u on the circle about v_b + s / T of radius R / T, met with |u| = g).
// Each is a boundary of the conflict test; the scan adds the values just either side of them, so that an interval
// between two of them, however narrow, is seen. Returns how many angles it wrote.
int trackTangencies(const Vec3& s3, const Vec3& vb3, double g, double radius, double horizon, double* out) noexcept {
  int n = 0;
  const double sx = s3.x(), sy = s3.y(), vx = vb3.x(), vy = vb3.y();
  const double d = std::hypot(sx, sy);
  if (!(g > 0.0) || !(d > radius)) return 0;
  const double half = std::asin(radius / d), base = std::atan2(-sy, -sx);
  for (const double side : {-1.0, 1.0}) {
    const double ex = std::cos(base + side * half), ey = std::sin(base + side * half);
    const double ve = vx * ex + vy * ey, disc = ve * ve - (vx * vx + vy * vy) + g * g;
    if (disc < 0.0) continue;
    for (const double root : {-1.0, 1.0}) {
      const double lambda = ve + root * std::sqrt(disc);
      out[n++] = std::atan2(vy - lambda * ey, vx - lambda * ex);
    }
  }
  if (std::isfinite(horizon) && horizon > 0.0) {
    // |u - c| = R / T with c = v_b + s / T, and |u| = g: two circles.
    const double cx = vx + sx / horizon, cy = vy + sy / horizon, rc = radius / horizon, dc = std::hypot(cx, cy);
    if (dc > 0.0 && dc <= g + rc && dc >= std::abs(g - rc)) {
      const double a = std::acos(std::clamp((g * g + dc * dc - rc * rc) / (2.0 * g * dc), -1.0, 1.0));
      const double toward = std::atan2(cy, cx);
      out[n++] = toward - a;
      out[n++] = toward + a;
    }
  }
  return n;
}

// One piece of the ownship's path: from t0 for `duration` at constant velocity, starting at p.
struct Segment {
  double t0 = 0.0;
  double duration = 0.0;
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
};

// The ownship's path for one value, as segments handed to `visit` (which returns true to stop), up to `horizon`.
// Kinematic changes are chords of `step` with exact end points: speed and vertical speed change linearly, the track
// turns at a constant rate (a chord of a turn from heading h over dh is g dt sinc(dh / 2) along h + dh / 2).
template <typename Visit>
void forEachSegment(const BandsParams& p, BandDimension dim, Manoeuvre man, const OwnshipState& own, double value,
                    double horizon, Visit&& visit) {
  const Vec3& v0 = own.velocity_mps;
  const double g0 = std::hypot(v0.x(), v0.y());
  const double h0 = headingOf(v0);
  Vec3 pos = own.position_m;
  double t = 0.0;
  const double dt = p.kinematic_step_s;
  // The changing phase, chord by chord; `chord(t, dt)` gives the chord velocity over [t, t + dt].
  auto changing = [&](double duration, auto&& chord) {
    while (t < duration && t < horizon) {
      const double d = std::min(dt, duration - t);
      const Vec3 c = chord(t, d);
      if (visit(Segment{t, d, pos, c})) return true;
      pos += c * d;
      t += d;
    }
    return false;
  };
  auto straight = [&](const Vec3& v) { if (t < horizon) visit(Segment{t, kInf, pos, v}); };

  switch (dim) {
    case BandDimension::kHorizontalDirection: {
      const Vec3 v1(g0 * std::cos(value), g0 * std::sin(value), v0.z());
      if (man == Manoeuvre::kKinematic && g0 > 0.0) {
        const double turn = wrapAngle(value - h0);
        const double rate = std::copysign(p.turn_rate_rad_s, turn);
        if (changing(std::abs(turn) / p.turn_rate_rad_s, [&](double ts, double d) {
              const double dh = rate * d;
              const double mid = h0 + rate * ts + 0.5 * dh;
              return Vec3(g0 * sinc(0.5 * dh) * std::cos(mid), g0 * sinc(0.5 * dh) * std::sin(mid), v0.z());
            }))
          return;
      }
      straight(v1);
      return;
    }
    case BandDimension::kHorizontalSpeed: {
      const Vec3 u = horizontalUnit(h0);
      const Vec3 v1(value * u.x(), value * u.y(), v0.z());
      if (man == Manoeuvre::kKinematic) {
        const double a = std::copysign(p.horizontal_accel_mps2, value - g0);
        if (changing(std::abs(value - g0) / p.horizontal_accel_mps2, [&](double ts, double d) {
              const double g = g0 + a * (ts + 0.5 * d);
              return Vec3(g * u.x(), g * u.y(), v0.z());
            }))
          return;
      }
      straight(v1);
      return;
    }
    case BandDimension::kVerticalSpeed: {
      const Vec3 v1(v0.x(), v0.y(), value);
      if (man == Manoeuvre::kKinematic) {
        const double a = std::copysign(p.vertical_accel_mps2, value - v0.z());
        if (changing(std::abs(value - v0.z()) / p.vertical_accel_mps2,
                     [&](double ts, double d) { return Vec3(v0.x(), v0.y(), v0.z() + a * (ts + 0.5 * d)); }))
          return;
      }
      straight(v1);
      return;
    }
    case BandDimension::kAltitude: {
      const double dz = value - own.position_m.z();
      const Vec3 level(v0.x(), v0.y(), 0.0);
      if (std::abs(dz) > kSameAltitude_m) {
        // Towards the vertical rate (at vertical_accel when kinematic, at once otherwise), then at the rate; the
        // chord that reaches the altitude is cut there, and the ownship levels off.
        const double w = std::copysign(p.vertical_rate_mps, dz);
        double vz = man == Manoeuvre::kKinematic ? v0.z() : w;
        while (t < horizon) {
          const double left = value - pos.z();
          double d = kInf, vz_next = w;
          if (vz != w) {
            const double need = std::abs(w - vz);
            d = need < p.vertical_accel_mps2 * dt ? need / p.vertical_accel_mps2 : dt;
            vz_next = need < p.vertical_accel_mps2 * dt ? w : vz + std::copysign(p.vertical_accel_mps2 * dt, w - vz);
          }
          const double vz_mean = std::isinf(d) ? w : 0.5 * (vz + vz_next);
          const bool reaches = vz_mean * left > 0.0 && std::abs(vz_mean) * d >= std::abs(left);
          if (reaches) d = left / vz_mean;
          const Vec3 c(v0.x(), v0.y(), vz_mean);
          if (visit(Segment{t, d, pos, c})) return;
          pos += c * d;
          t += d;
          vz = vz_next;
          if (reaches) {
            pos.z() = value;
            break;
          }
        }
      }
      straight(level);
      return;
    }
  }
}

}  // namespace

std::string_view toString(BandRegion r) noexcept {
  switch (r) {
    case BandRegion::kNone: return "none";
    case BandRegion::kFar: return "far";
    case BandRegion::kMid: return "mid";
    case BandRegion::kNear: return "near";
    case BandRegion::kRecovery: return "recovery";
  }
  return "?";
}

std::string_view toString(BandDimension d) noexcept {
  switch (d) {
    case BandDimension::kHorizontalDirection: return "horizontal_direction";
    case BandDimension::kHorizontalSpeed: return "horizontal_speed";
    case BandDimension::kVerticalSpeed: return "vertical_speed";
    case BandDimension::kAltitude: return "altitude";
  }
  return "?";
}

std::string_view toString(Manoeuvre m) noexcept {
  return m == Manoeuvre::kInstantaneous ? "instantaneous" : "kinematic";
}

BandsParams BandsParams::fromAlerting(const AlertingParams& alerting) {
  BandsParams p;
  p.level_count = alerting.level_count;
  for (int k = 0; k < alerting.level_count; ++k) {
    const AlertLevelSpec& l = alerting.levels[static_cast<std::size_t>(k)];
    p.levels[static_cast<std::size_t>(k)] = {l.volume, l.alerting_time_s};
  }
  p.lookahead_s = alerting.lookahead_s;
  return p;
}

void BandsParams::validate() const {
  if (level_count < 1 || level_count > kMaxAlertLevels)
    detail::throwPrecondition(kValidate, "level_count = " + std::to_string(level_count) + " must be in [1, 3]");
  for (int k = 0; k < level_count; ++k) {
    const BandLevel& l = levels[static_cast<std::size_t>(k)];
    const std::string at = "levels[" + std::to_string(k) + "]";
    try {
      l.volume.validate();
    } catch (const PreconditionError& e) {
      throw PreconditionError(std::string(kValidate) + ": " + at + ".volume: " + e.what());
    }
    requirePositive(at + ".time_s", l.time_s, true);
  }
  requirePositive("lookahead_s", lookahead_s, true);
  try {
    recovery_volume.validate();
  } catch (const PreconditionError& e) {
    throw PreconditionError(std::string(kValidate) + ": recovery_volume: " + e.what());
  }
  for (const auto& [field, x] :
       {std::pair{"speed_min_mps", speed_min_mps}, std::pair{"speed_max_mps", speed_max_mps},
        std::pair{"vertical_speed_max_mps", vertical_speed_max_mps}, std::pair{"vertical_rate_mps", vertical_rate_mps},
        std::pair{"altitude_span_m", altitude_span_m}, std::pair{"turn_rate_rad_s", turn_rate_rad_s},
        std::pair{"horizontal_accel_mps2", horizontal_accel_mps2},
        std::pair{"vertical_accel_mps2", vertical_accel_mps2}, std::pair{"kinematic_step_s", kinematic_step_s},
        std::pair{"step_direction_rad", step_direction_rad}, std::pair{"step_speed_mps", step_speed_mps},
        std::pair{"step_vertical_speed_mps", step_vertical_speed_mps}, std::pair{"step_altitude_m", step_altitude_m},
        std::pair{"edge_tolerance", edge_tolerance}})
    requirePositive(field, x);
  if (!(speed_min_mps < speed_max_mps)) {
    detail::throwPrecondition(kValidate, "speed_min_mps = " + detail::str(speed_min_mps) +
                                             " must be < speed_max_mps = " + detail::str(speed_max_mps));
  }
  const double smallest = std::min({step_direction_rad, step_speed_mps, step_vertical_speed_mps, step_altitude_m});
  if (!(edge_tolerance < smallest)) {
    detail::throwPrecondition(kValidate, "edge_tolerance = " + detail::str(edge_tolerance) +
                                             " must be < the smallest step, " + detail::str(smallest));
  }
}

BandsSolver::BandsSolver(const BandsParams& params, std::size_t max_intruders)
    : params_(params), max_intruders_(max_intruders) {
  params_.validate();
  std::size_t points = 0;
  for (const BandDimension dim : kBandDimensions) {
    const std::array<double, 2> r = range(dim, OwnshipState{});
    const double step = scanStep(params_, dim);
    points = std::max(points, static_cast<std::size_t>(std::ceil((r[1] - r[0]) / step)) + 1);
  }
  // The track's closed-form edges: per intruder and volume (levels and recovery) up to 3 radii x 6 angles x 2 sides.
  const std::size_t seeds = max_intruders * static_cast<std::size_t>(params_.level_count + 1) * 36;
  points_.reserve(points + seeds);
  masks_.reserve(points + seeds);
  // Every scan interval holds at most one change per bit (level_count levels and recovery), plus the two ends.
  const std::size_t edges = (points + seeds) * static_cast<std::size_t>(params_.level_count + 1) + 2;
  edges_.reserve(edges);
  bands_.reserve(edges);
  interval_masks_.reserve(edges);
}

std::array<double, 2> BandsSolver::range(BandDimension dim, const OwnshipState& own) const noexcept {
  switch (dim) {
    case BandDimension::kHorizontalDirection: return {-kPi, kPi};
    case BandDimension::kHorizontalSpeed: return {params_.speed_min_mps, params_.speed_max_mps};
    case BandDimension::kVerticalSpeed: return {-params_.vertical_speed_max_mps, params_.vertical_speed_max_mps};
    case BandDimension::kAltitude:
      return {own.position_m.z() - params_.altitude_span_m, own.position_m.z() + params_.altitude_span_m};
  }
  return {0.0, 0.0};
}

std::uint8_t BandsSolver::conflictMask(BandDimension dim, Manoeuvre man, const OwnshipState& own,
                                       std::span<const IntruderState> intruders, double value) const noexcept {
  const int levels = params_.level_count;
  std::array<double, kMaxAlertLevels + 1> horizon{};
  double longest = 0.0;
  for (int k = 0; k <= levels; ++k) {
    horizon[static_cast<std::size_t>(k)] =
        k < levels ? std::min(params_.levels[static_cast<std::size_t>(k)].time_s, params_.lookahead_s) : params_.lookahead_s;
    longest = std::max(longest, horizon[static_cast<std::size_t>(k)]);
  }
  const std::uint8_t all = static_cast<std::uint8_t>(((1u << levels) - 1u) | kRecoveryBit);
  std::uint8_t mask = 0;
  forEachSegment(params_, dim, man, own, value, longest, [&](const Segment& seg) {
    for (const IntruderState& b : intruders) {
      const Vec3 s = b.position_m + b.velocity_mps * seg.t0 - seg.p;
      const Vec3 v = b.velocity_mps - seg.v;
      for (int k = 0; k <= levels; ++k) {
        const std::uint8_t bit = k < levels ? static_cast<std::uint8_t>(1u << k) : kRecoveryBit;
        const double h = horizon[static_cast<std::size_t>(k)];
        if ((mask & bit) || h <= seg.t0) continue;
        const WellClearVolume& w = k < levels ? params_.levels[static_cast<std::size_t>(k)].volume : params_.recovery_volume;
        if (w.entryTime(s, v, std::min(seg.duration, h - seg.t0))) mask |= bit;
      }
    }
    return mask == all;
  });
  return mask;
}

namespace {
BandRegion regionOfMask(std::uint8_t mask, int levels) noexcept {
  for (int k = levels - 1; k >= 0; --k) {
    if (mask & (1u << k)) {
      const int from_top = levels - 1 - k;
      return from_top == 0 ? BandRegion::kNear : from_top == 1 ? BandRegion::kMid : BandRegion::kFar;
    }
  }
  return BandRegion::kNone;
}

void checkInput(const OwnshipState& own, std::span<const IntruderState> intruders, std::size_t max_intruders) {
  requireFinite(kCompute, "own.position_m", own.position_m);
  requireFinite(kCompute, "own.velocity_mps", own.velocity_mps);
  if (intruders.size() > max_intruders) {
    detail::throwPrecondition(kCompute, std::to_string(intruders.size()) + " intruders exceed the " +
                                            std::to_string(max_intruders) + " the solver was sized for");
  }
  for (std::size_t i = 0; i < intruders.size(); ++i) {
    const std::string at = "intruders[" + std::to_string(i) + "]";
    if (!intruders[i].position_m.allFinite()) requireFinite(kCompute, (at + ".position_m").c_str(), intruders[i].position_m);
    if (!intruders[i].velocity_mps.allFinite()) requireFinite(kCompute, (at + ".velocity_mps").c_str(), intruders[i].velocity_mps);
  }
}
}  // namespace

BandRegion BandsSolver::regionOf(BandDimension dim, Manoeuvre man, const OwnshipState& own,
                                 std::span<const IntruderState> intruders, double value) const {
  checkInput(own, intruders, max_intruders_);
  requireFinite("BandsSolver::regionOf", "value", value);
  return regionOfMask(conflictMask(dim, man, own, intruders, value), params_.level_count);
}

BandList BandsSolver::compute(BandDimension dim, Manoeuvre man, const OwnshipState& own,
                              std::span<const IntruderState> intruders) {
  checkInput(own, intruders, max_intruders_);
  const std::array<double, 2> r = range(dim, own);
  const double step = scanStep(params_, dim);
  const auto n = static_cast<std::size_t>(std::ceil((r[1] - r[0]) / step));
  auto at = [&](std::size_t i) { return i == n ? r[1] : r[0] + (r[1] - r[0]) * static_cast<double>(i) / static_cast<double>(n); };
  auto mask = [&](double x) { return conflictMask(dim, man, own, intruders, x); };

  // The scan, then each change of each bit refined to the test's boundary.
  // The scan's points: the grid, and for an instantaneous track the values either side of each closed-form edge.
  points_.clear();
  for (std::size_t i = 0; i <= n; ++i) points_.push_back(at(i));
  if (dim == BandDimension::kHorizontalDirection && man == Manoeuvre::kInstantaneous) {
    const double g = std::hypot(own.velocity_mps.x(), own.velocity_mps.y());
    for (const IntruderState& b : intruders) {
      for (int k = 0; k <= params_.level_count; ++k) {
        const WellClearVolume& w = k < params_.level_count ? params_.levels[static_cast<std::size_t>(k)].volume : params_.recovery_volume;
        const double horizon = k < params_.level_count ? std::min(params_.levels[static_cast<std::size_t>(k)].time_s, params_.lookahead_s) : params_.lookahead_s;
        const Vec3 rel = b.position_m - own.position_m;
        for (const double radius : {w.dthr_m, w.dmod_m, w.hmd_m}) {
          if (!(radius > 0.0)) continue;
          std::array<double, 6> angles{};
          const int m = trackTangencies(rel, b.velocity_mps, g, radius, horizon, angles.data());
          for (int j = 0; j < m; ++j) {
            for (const double side : {-1.0, 1.0}) {
              const double x = wrapAngle(angles[static_cast<std::size_t>(j)]) + side * kSeedOffset_rad;
              if (x > r[0] && x < r[1]) points_.push_back(x);
            }
          }
        }
      }
    }
    std::sort(points_.begin(), points_.end());
  }
  masks_.clear();
  for (const double x : points_) masks_.push_back(mask(x));
  edges_.clear();
  edges_.push_back(r[0]);
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const std::uint8_t changed = masks_[i] ^ masks_[i + 1];
    for (std::uint8_t bit = 1; bit != 0 && bit <= kRecoveryBit; bit = static_cast<std::uint8_t>(bit << 1)) {
      if (!(changed & bit)) continue;
      double lo = points_[i], hi = points_[i + 1];
      const bool lo_set = (masks_[i] & bit) != 0;
      while (hi - lo > params_.edge_tolerance) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;  // no double between them
        if (((mask(mid) & bit) != 0) == lo_set) lo = mid; else hi = mid;
      }
      edges_.push_back(0.5 * (lo + hi));
    }
  }
  edges_.push_back(r[1]);
  std::sort(edges_.begin(), edges_.end());

  // Each interval between two edges takes the mask of its middle; recovery only when every value is near.
  bands_.clear();
  interval_masks_.clear();
  bool all_near = true;
  double carry = edges_.front();  // the lower end of the next band (a point-like interval joins its neighbour)
  for (std::size_t j = 0; j + 1 < edges_.size(); ++j) {
    const double lo = carry, hi = edges_[j + 1];
    // An interval no wider than the scan's look either side of a closed-form edge is a touching point (a line
    // exactly tangent to a threshold), not a range anyone can fly: it joins the band before it (or after it).
    if (!(hi - lo > 4.0 * kSeedOffset_rad)) {
      if (!bands_.empty()) bands_.back().upper = hi; else continue;
      carry = hi;
      continue;
    }
    carry = hi;
    const std::uint8_t m = mask(0.5 * (lo + hi));
    const BandRegion region = regionOfMask(m, params_.level_count);
    all_near = all_near && region == BandRegion::kNear;
    bands_.push_back({lo, hi, region});
    interval_masks_.push_back(m);
  }
  std::size_t out = 0;
  for (std::size_t j = 0; j < bands_.size(); ++j) {
    Band b = bands_[j];
    if (all_near && !(interval_masks_[j] & kRecoveryBit)) b.region = BandRegion::kRecovery;
    if (out > 0 && bands_[out - 1].region == b.region) {
      bands_[out - 1].upper = b.upper;
    } else {
      bands_[out++] = b;
    }
  }
  bands_.resize(out);
  return {bands_.data(), bands_.size()};
}

}  // namespace deconflict::core

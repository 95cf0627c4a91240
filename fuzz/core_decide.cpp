// Fuzz target: one ES decision (core::decide) on states decoded from arbitrary bytes: finite or not, inside the
// bounds of bounds.hpp or past them, 0 to 4 intruders, any mode and parameters. Properties:
// - input that breaks a precondition (a non-finite value, a value past its bound, zero ownship speed, bad
//   parameters) throws PreconditionError; anything else returns, and no other exception escapes;
// - a decision holds finite numbers only (the predicted miss is +infinity only without intruders);
// - its verdict is honest: conflict exactly when an intruder conflicts or is inside; status inside exactly when one
//   is inside; no conflict means the current heading and elevation, mode none, status ok; priority lists distinct
//   intruders, the conflicting ones first, and most_urgent is the first of them;
// - when the status is ok and there is a conflict, flying the commanded velocity at constant speed leaves every
//   constrained intruder at or beyond A_t - 1e-6 m, the binding one at A_t within 1e-6 m (or, for a closest
//   approach so far ahead that one ulp of the angle moves the miss more, within tau |V_a| 1e-15, and far away within
//   the resolution of a cone margin: docs/design.md section 9.3), and the reported predicted miss is that miss (when
//   the ownship's elevation is inside the limits; past them the command may be the nearest limit, clearing by more;
//   and no intruder need be at A_t when the command leaves one without relative motion); an infeasible status means
//   no such command was found, so its best effort misses A_t.
#include "fuzz_support.hpp"

#include <deconflict/bounds.hpp>
#include <deconflict/core/avoidance.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace deconflict;
using namespace deconflict::core;
using deconflict::fuzz::fail;
using deconflict::fuzz::require;

constexpr double kTolerance_m = 1e-6;
constexpr std::size_t kMaxIntruders = 4;

// Reads doubles from the bytes. A tag byte picks how the next value is made, so the fuzzer controls magnitudes:
// raw bits (any double, NaN and infinities included), small integers, millimetres over +/-2,000 km, or one of the
// edge values of the bounds and of floating point.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  std::uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
  double number() {
    static const std::array<double, 16> kEdges = {
        0.0, -0.0, 1.0, -1.0, 1e-300, std::numeric_limits<double>::denorm_min(), kSpeedBound.max,
        std::nextafter(kSpeedBound.max, 2e3), kPositionBound.max, std::nextafter(kPositionBound.max, 2e7),
        kSafetyRadiusBound.max, 1e-12, std::numeric_limits<double>::quiet_NaN(),
        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), 556.0};
    switch (byte() % 4) {
      case 0: {
        std::uint64_t bits = 0;
        for (int i = 0; i < 8; ++i) bits = bits << 8 | byte();
        double x;
        std::memcpy(&x, &bits, sizeof x);
        return x;
      }
      case 1: return static_cast<double>(static_cast<std::int16_t>(byte() << 8 | byte())) / 8.0;
      case 2: {
        std::uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v = v << 8 | byte();
        return static_cast<double>(static_cast<std::int32_t>(v)) * 1e-3;
      }
      default: return kEdges[byte() % kEdges.size()];
    }
  }
  Vec3 vec() {
    const double x = number(), y = number(), z = number();
    return {x, y, z};
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

bool finiteAndWithin(const OwnshipState& own, const std::vector<IntruderState>& intruders) {
  if (!within(kPositionBound, own.position_m) || !within(kSpeedBound, own.velocity_mps)) return false;
  for (const IntruderState& b : intruders)
    if (!within(kPositionBound, b.position_m) || !within(kSpeedBound, b.velocity_mps)) return false;
  return true;
}

bool validParams(const AvoidanceParams& p) {
  try {
    p.validate();
    return true;
  } catch (const PreconditionError&) {
    return false;
  }
}

// Miss distance after flying v_a at constant velocity (the current range when the pair then recedes).
double missAfter(const OwnshipState& own, const IntruderState& b, const Vec3& v_a) {
  const Vec3 r = b.position_m - own.position_m;
  const ClosestApproach ca = closestApproach(r, b.velocity_mps - v_a);
  return ca.approach == Approach::kClosing ? ca.miss_m : r.norm();
}

std::string describe(const OwnshipState& own, const std::vector<IntruderState>& intruders, const AvoidanceParams& p,
                     const Decision& d) {
  std::string s = "own " + detail::shortest(own.position_m) + " " + detail::shortest(own.velocity_mps) + "; r_safe " +
                  detail::shortest(p.r_safe_m) + " c_r " + detail::shortest(p.c_r) + " mode " +
                  std::string(toString(p.mode)) + (p.protect_approaching ? " protect" : "") + " tol " +
                  detail::shortest(p.tangency_tolerance_m);
  for (const IntruderState& b : intruders) s += "; b " + detail::shortest(b.position_m) + " " + detail::shortest(b.velocity_mps);
  return s + " -> status " + std::string(toString(d.command.status)) + " mode " + std::string(toString(d.command.mode)) +
         " heading " + detail::shortest(d.command.heading_rad) + " elevation " + detail::shortest(d.command.elevation_rad);
}

void checkDecision(const OwnshipState& own, const std::vector<IntruderState>& intruders, const AvoidanceParams& p,
                   const Decision& d, const std::vector<IntruderAssessment>& a, const std::vector<int>& priority) {
  const std::string state = describe(own, intruders, p, d);
  const AvoidanceCommand& c = d.command;
  require(std::isfinite(c.heading_rad) && std::isfinite(c.elevation_rad), "no non-finite number in any output", state);
  require(std::isfinite(c.predicted_min_miss_m) || (intruders.empty() && c.predicted_min_miss_m > 0.0),
          "no non-finite number in any output", "predicted_min_miss_m: " + state);
  bool any_conflict = false, any_inside = false;
  std::size_t conflicting = 0;
  for (const IntruderAssessment& x : a) {
    require(std::isfinite(x.range_m) && std::isfinite(x.approach.tau_s) && std::isfinite(x.approach.miss_m) &&
                std::isfinite(x.r_res_m) && x.cone_axis.allFinite() && std::isfinite(x.cos_delta) &&
                std::isfinite(x.sin_delta),
            "no non-finite number in any output", "assessment: " + state);
    any_conflict = any_conflict || x.conflict;
    any_inside = any_inside || x.inside;
    conflicting += x.conflict ? 1 : 0;
  }
  require(d.conflict == (any_conflict || any_inside), "conflict exactly when an intruder conflicts or is inside", state);
  require((c.status == Status::kInside) == any_inside, "status inside exactly when an intruder is inside", state);
  if (!d.conflict) {
    require(c.status == Status::kOk && c.mode == Mode::kNone, "no conflict: status ok, mode none", state);
    require(c.heading_rad == headingOf(own.velocity_mps) && c.elevation_rad == elevationOf(own.velocity_mps),
            "no conflict: the current heading and elevation", state);
  }
  require(d.priority_count <= intruders.size(), "priority holds at most every intruder", state);
  std::vector<bool> listed(intruders.size(), false);
  for (std::size_t k = 0; k < d.priority_count; ++k) {
    const int i = priority[k];
    require(i >= 0 && static_cast<std::size_t>(i) < intruders.size() && !listed[static_cast<std::size_t>(i)],
            "priority lists distinct intruders", state);
    listed[static_cast<std::size_t>(i)] = true;
    require(a[static_cast<std::size_t>(i)].conflict == (k < conflicting), "priority lists the conflicting intruders first", state);
  }
  if (conflicting > 0) require(d.most_urgent == priority[0], "most_urgent is the first conflicting intruder", state);
  if (!d.conflict || c.status == Status::kInside) return;

  // The command flown at constant speed against the constrained intruders.
  const Vec3 v = velocityFrom(own.velocity_mps.norm(), c.heading_rad, c.elevation_rad);
  const std::size_t constrained = p.protect_approaching ? d.priority_count : conflicting;
  const double alert = p.alertThreshold();
  double worst = std::numeric_limits<double>::infinity(), resolution = 0.0;
  bool co_moving = false;  // some constrained intruder left without relative motion
  for (std::size_t k = 0; k < constrained; ++k) {
    const IntruderState& b = intruders[static_cast<std::size_t>(priority[k])];
    worst = std::min(worst, missAfter(own, b, v));
    const ClosestApproach ca = closestApproach(b.position_m - own.position_m, b.velocity_mps - v);
    co_moving = co_moving || ca.approach == Approach::kNoRelativeMotion;
    resolution = std::max(resolution, std::max(ca.tau_s, 0.0) * v.norm() * 1e-15);
    // A tangency found through cone margins resolves to about |R|^2 eps / A_t (a margin compares cosines near 1, and
    // one ulp of it moves the miss by about |R|^2 / A_t times that): 1.7e-6 m at 1.8e6 m of range, past the 1e-6 m
    // (docs/design.md section 9.3; found by this target).
    const double range = (b.position_m - own.position_m).norm();
    resolution = std::max(resolution, range * range * 4.0 * std::numeric_limits<double>::epsilon() / alert);
  }
  const double tolerance = std::max(kTolerance_m, resolution);
  if (c.status == Status::kOk) {
    require(worst >= alert - tolerance, "ok: every constrained intruder ends at or beyond A_t - 1e-6 m",
            state + "; worst miss " + detail::shortest(worst) + ", A_t " + detail::shortest(alert));
    // An ownship climbing or diving past the elevation limits is first brought back to the nearest limit, and that
    // alone may clear by more than A_t: the command is then that limit, not a tangent (the first input this target
    // found, kept as corpus/core_decide/regression_own_elevation_outside_limits.bin).
    // A command that leaves a constrained intruder without relative motion (|V_ab| below 1e-6 m/s: design.md section
    // 4.1) leaves it at its range, so the binding one need not be at A_t. Against an intruder flying almost as the
    // ownship does, the command that clears (the smallest change, or the first clear point of the best effort's path)
    // can be such a command: a V_ab on the cone but slower than 1e-6 m/s, or the co-moving velocity itself where V_ab
    // passes through zero and its direction jumps from inside the cone to outside (docs/reliability.md finding 6;
    // corpus/core_decide/regression_co_moving_*.bin).
    const double theta = elevationOf(own.velocity_mps);
    if (theta <= p.climb_max_rad && theta >= -p.dive_max_rad) {
      if (!co_moving)
        require(worst <= alert + tolerance, "ok: the binding intruder ends at A_t within 1e-6 m",
                state + "; worst miss " + detail::shortest(worst) + ", A_t " + detail::shortest(alert));
      require(std::abs(c.predicted_min_miss_m - worst) <= tolerance, "ok: predicted_min_miss_m is the miss flown", state);
    }
  } else {
    require(worst < alert + tolerance, "infeasible: the best effort does not clear A_t",
            state + "; worst miss " + detail::shortest(worst) + ", A_t " + detail::shortest(alert));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > fuzz::kMaxInput) return 0;
  Bytes in(data, size);
  const std::uint8_t shape = in.byte();
  AvoidanceParams p;
  p.mode = static_cast<ModePolicy>(shape % 4);
  p.protect_approaching = (shape & 4) != 0;
  if (shape & 8) p.r_safe_m = in.number();
  if (shape & 16) p.c_r = in.number();
  if (shape & 32) p.tangency_tolerance_m = in.number();
  if (shape & 64) {
    p.climb_max_rad = in.number();
    p.dive_max_rad = in.number();
  }
  OwnshipState own{in.vec(), in.vec()};
  SideLock lock;
  if (shape & 128) {
    const std::uint8_t sides = in.byte();
    lock.horizontal = sides % 3 - 1;
    lock.vertical = sides / 3 % 3 - 1;
  }
  std::vector<IntruderState> intruders(in.byte() % (kMaxIntruders + 1));
  for (IntruderState& b : intruders) b = {in.vec(), in.vec()};

  std::vector<IntruderAssessment> assessments(intruders.size());
  std::vector<int> priority(intruders.size());
  const bool valid = finiteAndWithin(own, intruders) && own.velocity_mps.squaredNorm() > 0.0 && validParams(p);
  Decision d;
  try {
    d = decide(own, intruders, p, lock, assessments, priority);
  } catch (const PreconditionError& e) {
    if (valid) fail("valid input is decided, not refused", e.what());
    return 0;
  }
  if (!valid) fail("input past a precondition throws PreconditionError", describe(own, intruders, p, d));
  checkDecision(own, intruders, p, d, assessments, priority);
  return 0;
}

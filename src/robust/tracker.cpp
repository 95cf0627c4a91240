// Intruder tracking (include/deconflict/robust/tracker.hpp): a windowed weighted least-squares fit per track for exact
// reports, an interacting-multiple-model filter for noisy ones.
#include <deconflict/robust/tracker.hpp>

#include <deconflict/core/plan.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

namespace deconflict::robust {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Floors of the anchoring weights: they only keep 1/sigma^2 finite with exact reports (sigma = 0), where the
// newest report must win outright; a micrometre is far below anything a position is used for.
constexpr double kAnchorFloorM = 1e-6;
constexpr double kAnchorFloorMps = 1e-6;
// Deviation from the fitted motion assumed when older reports are carried forward to the newest time: it makes
// an old report count less than a new one (the motion may have changed since). 0.5 m/s^2 is a gentle manoeuvre.
constexpr double kUnmodelledAccelerationMps2 = 0.5;
// Velocity residuals below this (m/s) are round-off of exact reports, not an unexplained motion.
constexpr double kResidualRoundOffMps = 1e-9;
// Fitted parameters beyond CV's (per model): the penalty of the model test.
constexpr double kExtraParameters[kMotionModels] = {0.0, 1.0, 3.0};

// A report's 1-sigma: the larger of what it states horizontally and vertically, with the navigation sigma in
// quadrature; the nominal when it states neither.
double reportSigma(double stated_h, double stated_v, double nav, double nominal) noexcept {
  if (std::isnan(stated_h) && std::isnan(stated_v)) return nominal;
  const double stated = std::isnan(stated_v) ? stated_h : std::isnan(stated_h) ? stated_v : std::max(stated_h, stated_v);
  return std::hypot(stated, nav);
}

// The filter's per-axis sigma of one component: what the report states on that axis (the other axis's figure when
// it states only one), or the nominal less the navigation part it includes.
double axisSigma(double stated, double other, double nav, double nominal) noexcept {
  if (std::isnan(stated) && std::isnan(other)) return std::sqrt(std::max(0.0, nominal * nominal - nav * nav));
  return std::isnan(stated) ? other : stated;
}

constexpr double kGravityMps2 = 9.80665;
// The unmodelled acceleration's density is a_u^2 times this (s): a velocity walk of a_u per second's sqrt.
constexpr double kUnmodelledTimeS = 1.0;
// Below this horizontal speed (m/s) a turn rate is not defined: the CT model flies straight.
constexpr double kTurnSpeedMinMps = 1.0;
// The smallest variance a filtered position may be measured with (m^2): keeps the innovation covariance invertible
// when a correlated error leaves no white part (its own variance carries the error).
constexpr double kWhiteFloorM2 = 1e-6;

// The one-axis transition of model m over dt (state [p, v, a, b]), and its process noise.
struct AxisModel {
  Eigen::Matrix4d F;
  Eigen::Matrix4d Q;
};
// `em1` is expm1(-dt / tau), CA's fade over the step (its caller's, once for every axis).
AxisModel axisModel(MotionModel m, bool vertical, double dt, double w, double tau, double em1, double unmodelled_var,
                    double jerk_density, double bias_phi, double bias_var) noexcept {
  AxisModel am{Eigen::Matrix4d::Identity(), Eigen::Matrix4d::Zero()};
  Eigen::Matrix4d& F = am.F;
  Eigen::Matrix4d& Q = am.Q;
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  // Every model: an unmodelled continuous white acceleration of density q (m^2/s^3: the velocity walks by sqrt(q)
  // per sqrt(s)), consistent over any step, so that rare, late and irregular reports see the same process.
  Q(0, 0) = unmodelled_var * dt3 / 3.0;
  Q(0, 1) = Q(1, 0) = unmodelled_var * dt2 / 2.0;
  Q(1, 1) = unmodelled_var * dt;
  const MotionModel k = (vertical && m == MotionModel::kConstantTurn) ? MotionModel::kConstantVelocity : m;
  switch (k) {
    case MotionModel::kConstantVelocity:
      F(0, 1) = dt;
      F(2, 2) = 0.0;  // no acceleration
      break;
    case MotionModel::kConstantTurn: {
      // da/dt = -w^2 v (a planar turn at w, per axis), integrated exactly; w -> 0 is the constant-acceleration line.
      const double wt = w * dt;
      double s_w, c_w2;  // sin(w dt) / w, (1 - cos(w dt)) / w^2
      if (std::abs(wt) < 1e-4) {
        s_w = dt * (1.0 - wt * wt / 6.0);
        c_w2 = dt2 / 2.0 * (1.0 - wt * wt / 12.0);
      } else {
        s_w = std::sin(wt) / w;
        c_w2 = (1.0 - std::cos(wt)) / (w * w);
      }
      const double c = std::cos(wt);
      F(0, 1) = s_w;
      F(0, 2) = c_w2;
      F(1, 1) = c;
      F(1, 2) = s_w;
      F(2, 1) = -w * w * s_w;
      F(2, 2) = c;
      break;
    }
    case MotionModel::kConstantAcceleration: {
      // Singer: a fades with tau; p and v integrate it exactly.
      const double x = dt / tau;
      F(0, 1) = dt;
      F(0, 2) = tau * tau * (x + em1);
      F(1, 2) = -tau * em1;
      F(2, 2) = 1.0 + em1;
      break;
    }
  }
  if (k == MotionModel::kConstantAcceleration) {
    // The acceleration's own change, a white jerk (dt small against tau) of the manoeuvre's spectral density. (CT's
    // turn-rate walk is its filter's, turnPredict: here CT is the exact turn at w with the unmodelled noise.)
    const double q = jerk_density;
    Q(0, 0) += q * dt3 * dt2 / 20.0;
    Q(0, 1) += q * dt2 * dt2 / 8.0;
    Q(0, 2) += q * dt3 / 6.0;
    Q(1, 1) += q * dt3 / 3.0;
    Q(1, 2) += q * dt2 / 2.0;
    Q(2, 2) += q * dt;
    Q(1, 0) = Q(0, 1);
    Q(2, 0) = Q(0, 2);
    Q(2, 1) = Q(1, 2);
  }
  // The correlated report error: first-order Gauss-Markov between reports.
  F(3, 3) = bias_phi;
  Q(3, 3) = bias_var * (1.0 - bias_phi * bias_phi);
  return am;
}

// ---- CT's horizontal filter: a nearly-coordinated turn with the turn rate in the state ----
// State [p_x, p_y, v_x, v_y, w, b_x, b_y]: the velocity turns at w (its along-track part never changes: a
// coordinated turn holds its speed), w walks (turn_bank_wander), b is the correlated report error as per axis.
using TurnVector = Eigen::Matrix<double, 7, 1>;
using TurnMatrix = Eigen::Matrix<double, 7, 7>;
constexpr Eigen::Index kTw = 4;  // w's index

// The per-axis [p, v, a, b] states of x and y as CT's: w = (v x a)_z / |v_h|^2 within the bound, linearised (the
// along-track part of a is a speed change, which a coordinated turn does not make: it is dropped).
void toTurn(const Eigen::Vector4d& ex, const Eigen::Matrix4d& Px, const Eigen::Vector4d& ey, const Eigen::Matrix4d& Py,
            double a_max, TurnVector& h, TurnMatrix& P) noexcept {
  const double vx = ex(1), vy = ey(1), ax = ex(2), ay = ey(2);
  const double v2 = vx * vx + vy * vy;
  double w = 0.0;
  double jw[8] = {};  // J's w row: w's derivatives in [x's p, v, a, b, y's p, v, a, b]
  if (v2 > kTurnSpeedMinMps * kTurnSpeedMinMps) {
    const double bound = a_max / std::sqrt(v2);
    w = std::clamp((vx * ay - vy * ax) / v2, -bound, bound);
    jw[1] = (ay - 2.0 * vx * w) / v2;
    jw[2] = -vy / v2;
    jw[5] = (-ax - 2.0 * vy * w) / v2;
    jw[6] = vx / v2;
  }
  h << ex(0), ey(0), vx, vy, w, ex(3), ey(3);
  constexpr int kFrom[7] = {0, 4, 1, 5, -1, 3, 7};  // the per-axis index each of CT's but w is
  if (Px.allFinite() && Py.allFinite() && std::isfinite(jw[1]) && std::isfinite(jw[2]) && std::isfinite(jw[5]) &&
      std::isfinite(jw[6])) {
    // J B J^T below written out over J's nonzero terms, with Eigen's bits (fromTurn's note): its product kernel sums
    // in index order from +0, and every sum but w's variance has at most two nonzero terms (B is block-diagonal).
    const auto b = [&](int r, int c) { return r < 4 ? (c < 4 ? Px(r, c) : 0.0) : (c >= 4 ? Py(r - 4, c - 4) : 0.0); };
    double T[7][8];  // J B, row by row
    for (int c = 0; c < 8; ++c) {
      for (int r = 0; r < 7; ++r)
        if (r != kTw) T[r][c] = 0.0 + b(kFrom[r], c);
      T[kTw][c] = c < 4 ? 0.0 + jw[1] * b(1, c) + jw[2] * b(2, c) : 0.0 + jw[5] * b(5, c) + jw[6] * b(6, c);
    }
    for (int r = 0; r < 7; ++r) {
      const double* t = T[r];
      for (int c = 0; c < 7; ++c)
        if (c != kTw) P(r, c) = 0.0 + t[kFrom[c]];
      if (r != kTw) P(r, kTw) = kFrom[r] < 4 ? 0.0 + t[1] * jw[1] + t[2] * jw[2] : 0.0 + t[5] * jw[5] + t[6] * jw[6];
    }
    const double* t = T[kTw];
    P(kTw, kTw) = 0.0 + t[1] * jw[1] + t[2] * jw[2] + t[5] * jw[5] + t[6] * jw[6];
    return;
  }
  Eigen::Matrix<double, 7, 8> J = Eigen::Matrix<double, 7, 8>::Zero();
  J(0, 0) = J(1, 4) = J(2, 1) = J(3, 5) = J(5, 3) = J(6, 7) = 1.0;
  for (Eigen::Index k = 0; k < 8; ++k) J(kTw, k) = jw[k];
  Eigen::Matrix<double, 8, 8> B = Eigen::Matrix<double, 8, 8>::Zero();
  B.topLeftCorner<4, 4>() = Px;
  B.bottomRightCorner<4, 4>() = Py;
  P = J * B * J.transpose();
}

// CT's state as per-axis [p, v, a, b] of x and y: a = w x v (linearised), the x-y covariance dropped.
void fromTurn(const TurnVector& h, const TurnMatrix& P, Eigen::Vector4d& ex, Eigen::Matrix4d& Px, Eigen::Vector4d& ey,
              Eigen::Matrix4d& Py) noexcept {
  const double vx = h(2), vy = h(3), w = h(kTw);
  ex << h(0), vx, -w * vy, h(5);
  ey << h(1), vy, w * vx, h(6);
  if (P.allFinite() && std::isfinite(vx) && std::isfinite(vy) && std::isfinite(w)) {
    // J P J^T below written out over J's nonzero terms, with Eigen's bits: its product kernel sums J's zero terms
    // too, from +0, which with finite operands only turns a -0 into +0 (the `0.0 +`); every sum has at most two
    // nonzero terms, so its order is immaterial. (A NaN or infinity spreads through the zero terms: the product then.)
    const double mw = -w, mvy = -vy;
    double T[8][7];  // J P, row by row
    for (Eigen::Index c = 0; c < 7; ++c) {
      T[0][c] = 0.0 + P(0, c);
      T[1][c] = 0.0 + P(2, c);
      T[2][c] = 0.0 + mw * P(3, c) + mvy * P(4, c);
      T[3][c] = 0.0 + P(5, c);
      T[4][c] = 0.0 + P(1, c);
      T[5][c] = 0.0 + P(3, c);
      T[6][c] = 0.0 + w * P(2, c) + vx * P(4, c);
      T[7][c] = 0.0 + P(6, c);
    }
    for (Eigen::Index r = 0; r < 4; ++r) {
      const double* t = T[r];
      Px(r, 0) = 0.0 + t[0];
      Px(r, 1) = 0.0 + t[2];
      Px(r, 2) = 0.0 + t[3] * mw + t[4] * mvy;
      Px(r, 3) = 0.0 + t[5];
      const double* u = T[r + 4];
      Py(r, 0) = 0.0 + u[1];
      Py(r, 1) = 0.0 + u[3];
      Py(r, 2) = 0.0 + u[2] * w + u[4] * vx;
      Py(r, 3) = 0.0 + u[6];
    }
    return;
  }
  Eigen::Matrix<double, 8, 7> J = Eigen::Matrix<double, 8, 7>::Zero();
  J(0, 0) = J(1, 2) = J(3, 5) = 1.0;
  J(2, 3) = -w;
  J(2, kTw) = -vy;
  J(4, 1) = J(5, 3) = J(7, 6) = 1.0;
  J(6, 2) = w;
  J(6, kTw) = vx;
  const Eigen::Matrix<double, 8, 8> B = J * P * J.transpose();
  Px = B.topLeftCorner<4, 4>();
  Py = B.bottomRightCorner<4, 4>();
}

// CT's horizontal state over dt (an EKF step): the exact turn at w, its Jacobian in w; the process noise the
// unmodelled white acceleration per axis (density q_u), the turn rate's walk (cross-track acceleration density q_n,
// w's q_n / |v_h|^2, with what it does to v and p within the step), the correlated error's Gauss-Markov step.
void turnPredict(TurnVector& h, TurnMatrix& P, double dt, double q_u, double q_n, double bias_phi, double bias_var) noexcept {
  const double vx = h(2), vy = h(3), w = h(kTw);
  const double wt = w * dt, dt2 = dt * dt, dt3 = dt2 * dt;
  double sw, cw, dsw, dcw;  // sin(w dt) / w, (1 - cos(w dt)) / w, and their derivatives in w
  const double s = std::sin(wt), c = std::cos(wt);  // once: the calls are not merged (errno)
  if (std::abs(wt) < 1e-4) {
    sw = dt * (1.0 - wt * wt / 6.0);
    cw = dt * wt / 2.0 * (1.0 - wt * wt / 12.0);
    dsw = -w * dt3 / 3.0;
    dcw = dt2 / 2.0 * (1.0 - wt * wt / 4.0);
  } else {
    sw = s / w;
    cw = (1.0 - c) / w;
    dsw = (dt * c - sw) / w;
    dcw = (dt * s - cw) / w;
  }
  const double vx1 = c * vx - s * vy, vy1 = s * vx + c * vy;
  TurnMatrix F = TurnMatrix::Identity();
  F(0, 2) = sw;
  F(0, 3) = -cw;
  F(0, kTw) = dsw * vx - dcw * vy;
  F(1, 2) = cw;
  F(1, 3) = sw;
  F(1, kTw) = dcw * vx + dsw * vy;
  F(2, 2) = c;
  F(2, 3) = -s;
  F(2, kTw) = -dt * vy1;
  F(3, 2) = s;
  F(3, 3) = c;
  F(3, kTw) = dt * vx1;
  F(5, 5) = F(6, 6) = bias_phi;
  h(0) += sw * vx - cw * vy;
  h(1) += cw * vx + sw * vy;
  h(2) = vx1;
  h(3) = vy1;
  h(5) *= bias_phi;
  h(6) *= bias_phi;
  TurnMatrix Q = TurnMatrix::Zero();
  for (Eigen::Index k = 0; k < 2; ++k) {
    Q(k, k) = q_u * dt3 / 3.0;
    Q(k, k + 2) = Q(k + 2, k) = q_u * dt2 / 2.0;
    Q(k + 2, k + 2) = q_u * dt;
  }
  const double v2 = vx * vx + vy * vy;
  if (q_n > 0.0 && v2 > kTurnSpeedMinMps * kTurnSpeedMinMps) {
    // A white change of w at density q_w: the velocity's change is it times g = (-v_y, v_x) (a = w x v), integrated.
    const double q_w = q_n / v2;
    const double g[2] = {-vy, vx};
    Q(kTw, kTw) += q_w * dt;
    for (Eigen::Index i = 0; i < 2; ++i) {
      const double gi = g[static_cast<std::size_t>(i)];
      Q(i + 2, kTw) += q_w * dt2 / 2.0 * gi;
      Q(i, kTw) += q_w * dt3 / 6.0 * gi;
      Q(kTw, i + 2) = Q(i + 2, kTw);
      Q(kTw, i) = Q(i, kTw);
      for (Eigen::Index j = 0; j < 2; ++j) {
        const double gg = gi * g[static_cast<std::size_t>(j)];
        Q(i, j) += q_w * dt3 * dt2 / 20.0 * gg;
        Q(i, j + 2) += q_w * dt2 * dt2 / 8.0 * gg;
        Q(j + 2, i) = Q(i, j + 2);
        Q(i + 2, j + 2) += q_w * dt3 / 3.0 * gg;
      }
    }
  }
  Q(5, 5) = Q(6, 6) = bias_var * (1.0 - bias_phi * bias_phi);
  P = F * P * F.transpose() + Q;
}

// w within the bound a_max / |v_h| (a mean beyond it is noise, not a turn an aircraft of the class flies).
void clampTurnRate(TurnVector& h, double a_max) noexcept {
  const double v2 = h(2) * h(2) + h(3) * h(3);
  if (!(v2 > kTurnSpeedMinMps * kTurnSpeedMinMps)) {
    h(kTw) = 0.0;
    return;
  }
  const double bound = a_max / std::sqrt(v2);
  h(kTw) = std::clamp(h(kTw), -bound, bound);
}

// The factor that scales a variance `var` (and its row and column: a congruence, which keeps a covariance positive
// semi-definite) down to `cap`; 1 when it is within it.
double capRatio(double var, double cap) noexcept { return var > cap ? std::sqrt(cap / var) : 1.0; }

}  // namespace

void TrackerParams::validate() const {
  constexpr const char* kFn = "TrackerParams::validate";
  if (window < 2 || window > kMaxWindow) {
    detail::throwPrecondition(kFn, "window = " + std::to_string(window) + " must be in [2, " + std::to_string(kMaxWindow) + "]");
  }
  auto positive = [&](const char* name, double x) {
    requireFinite(kFn, name, x);
    if (!(x > 0.0)) detail::throwPrecondition(kFn, std::string(name) + " = " + detail::str(x) + " must be > 0");
  };
  auto nonNegative = [&](const char* name, double x) {
    requireFinite(kFn, name, x);
    if (!(x >= 0.0)) detail::throwPrecondition(kFn, std::string(name) + " = " + detail::str(x) + " must be >= 0");
  };
  positive("max_age_s", max_age_s);
  positive("drop_after_s", drop_after_s);
  nonNegative("position_sigma_m", position_sigma_m);
  nonNegative("velocity_sigma_mps", velocity_sigma_mps);
  nonNegative("nav_position_sigma_m", nav_position_sigma_m);
  nonNegative("nav_velocity_sigma_mps", nav_velocity_sigma_mps);
  nonNegative("position_correlation_s", position_correlation_s);
  positive("sigma_floor_mps", sigma_floor_mps);
  positive("acceleration_persistence_s", acceleration_persistence_s);
  nonNegative("unmodelled_acceleration_h_mps2", unmodelled_acceleration_h_mps2);
  nonNegative("unmodelled_acceleration_v_mps2", unmodelled_acceleration_v_mps2);
  requireFinite(kFn, "manoeuvre_bank_rad", manoeuvre_bank_rad);
  if (!(manoeuvre_bank_rad >= 0.0 && manoeuvre_bank_rad < 1.5)) {
    detail::throwPrecondition(kFn, "manoeuvre_bank_rad = " + detail::str(manoeuvre_bank_rad) + " must be in [0, 1.5)");
  }
  requireFinite(kFn, "turn_bank_wander_rad", turn_bank_wander_rad);
  if (!(turn_bank_wander_rad >= 0.0 && turn_bank_wander_rad < 1.5)) {
    detail::throwPrecondition(kFn, "turn_bank_wander_rad = " + detail::str(turn_bank_wander_rad) + " must be in [0, 1.5)");
  }
  requireFinite(kFn, "non_manoeuvring_probability", non_manoeuvring_probability);
  if (!(non_manoeuvring_probability >= 0.0 && non_manoeuvring_probability <= 1.0)) {
    detail::throwPrecondition(kFn, "non_manoeuvring_probability = " + detail::str(non_manoeuvring_probability) +
                                       " must be in [0, 1]");
  }
}

Tracker::Tracker(const TrackerParams& params, std::size_t capacity) : params_(params) {
  params_.validate();
  if (capacity == 0) detail::throwPrecondition("Tracker", "capacity must be >= 1");
  tracks_.resize(capacity);
  for (Track& t : tracks_) {
    t.ring.resize(static_cast<std::size_t>(params_.window));
    t.after.resize(static_cast<std::size_t>(params_.window));
  }
  estimates_.resize(capacity);
  // The filter's process noise from the physical bounds (tracker.hpp): Singer's sigma_m^2 = a_max^2 (1 - P_0) / 3,
  // a_max = g tan(bank) horizontally and half of it vertically, a jerk density of 2 sigma_m^2 / tau.
  a_max_h_ = kGravityMps2 * std::tan(params_.manoeuvre_bank_rad);
  const double unmodelled[2] = {params_.unmodelled_acceleration_h_mps2, params_.unmodelled_acceleration_v_mps2};
  for (int k = 0; k < 2; ++k) {
    manoeuvre_var_[k] = manoeuvreAccelerationVariance(params_, k == 1);
    jerk_density_[k] = 2.0 * manoeuvre_var_[k] / params_.acceleration_persistence_s;
    unmodelled_var_[k] = unmodelled[k] * unmodelled[k] * kUnmodelledTimeS;
  }
  turn_density_ = turnAccelerationDensity(params_);
  const double p0 = params_.non_manoeuvring_probability;
  mode_prior_ = {p0, 0.5 * (1.0 - p0), 0.5 * (1.0 - p0)};
}

AxisTransition axisTransition(const TrackerParams& params, MotionModel m, bool vertical, double dt_s, double w) noexcept {
  const double a_max = kGravityMps2 * std::tan(params.manoeuvre_bank_rad) * (vertical ? 0.5 : 1.0);
  const double sigma_m2 = a_max * a_max * (1.0 - params.non_manoeuvring_probability) / 3.0;
  const double u = vertical ? params.unmodelled_acceleration_v_mps2 : params.unmodelled_acceleration_h_mps2;
  const double tau = params.acceleration_persistence_s;
  const AxisModel am = axisModel(m, vertical, dt_s, w, tau, std::expm1(-(dt_s / tau)), u * u * kUnmodelledTimeS,
                                 2.0 * sigma_m2 / params.acceleration_persistence_s, 0.0, 0.0);
  return {am.F.topLeftCorner<3, 3>(), am.Q.topLeftCorner<3, 3>()};
}

double manoeuvreAcceleration(const TrackerParams& params) noexcept {
  return kGravityMps2 * std::tan(params.manoeuvre_bank_rad);
}

double turnAccelerationDensity(const TrackerParams& params) noexcept {
  const double a = kGravityMps2 * params.turn_bank_wander_rad;
  return a * a / params.acceleration_persistence_s;
}

double manoeuvreAccelerationVariance(const TrackerParams& params, bool vertical) noexcept {
  const double a_max = kGravityMps2 * std::tan(params.manoeuvre_bank_rad) * (vertical ? 0.5 : 1.0);
  return a_max * a_max * (1.0 - params.non_manoeuvring_probability) / 3.0;
}

const MotionEstimate* Tracker::find(int id) const noexcept {
  for (std::size_t i = 0; i < live_; ++i)
    if (estimates_[i].id == id) return &estimates_[i];
  return nullptr;
}

void Tracker::update(double t_s, std::span<const core::IntruderState> reports) {
  constexpr const char* kFn = "Tracker::update";
  requireFinite(kFn, "t_s", t_s);
  if (!(t_s > last_t_)) {
    detail::throwPrecondition(kFn, "t_s = " + detail::str(t_s) + " must be after the previous update, " +
                                       detail::str(last_t_));
  }
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const core::IntruderState& r = reports[i];
    requireFinite(kFn, "reports[].position_m", r.position_m);
    requireFinite(kFn, "reports[].velocity_mps", r.velocity_mps);
    if (r.id < 0) detail::throwPrecondition(kFn, "reports[" + std::to_string(i) + "].id = " + std::to_string(r.id) + " must be >= 0");
    if (!std::isnan(r.time_s) && !(std::isfinite(r.time_s) && r.time_s <= t_s)) {
      detail::throwPrecondition(kFn, "reports[" + std::to_string(i) + "].time_s = " + detail::str(r.time_s) +
                                         " must be finite and <= t_s = " + detail::str(t_s));
    }
    for (const auto& [name, x] : {std::pair{"position_sigma_h_m", r.position_sigma_h_m},
                                  std::pair{"position_sigma_v_m", r.position_sigma_v_m},
                                  std::pair{"velocity_sigma_h_mps", r.velocity_sigma_h_mps},
                                  std::pair{"velocity_sigma_v_mps", r.velocity_sigma_v_mps}}) {
      if (!std::isnan(x) && !(std::isfinite(x) && x >= 0.0)) {
        detail::throwPrecondition(kFn, "reports[" + std::to_string(i) + "]." + name + " = " + detail::str(x) +
                                           " must be NaN (not stated) or finite and >= 0");
      }
    }
    for (std::size_t j = 0; j < i; ++j)
      if (reports[j].id == r.id) detail::throwPrecondition(kFn, "id " + std::to_string(r.id) + " is reported twice");
  }
  // Drop silent tracks, keeping the others in first-report order.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < live_; ++i) {
    if (t_s - tracks_[i].last_s >= params_.drop_after_s) continue;
    if (kept != i) std::swap(tracks_[kept], tracks_[i]);
    ++kept;
  }
  live_ = kept;
  Imm work;  // the filter of the track at hand, unpacked
  for (const core::IntruderState& r : reports) {
    std::size_t k = 0;
    while (k < live_ && tracks_[k].id != r.id) ++k;
    if (k == live_) {
      if (live_ == tracks_.size()) {
        detail::throwPrecondition(kFn, "more than " + std::to_string(tracks_.size()) + " tracks at t_s = " + detail::str(t_s));
      }
      Track& fresh = tracks_[live_++];
      fresh.id = r.id;
      fresh.count = 0;
      fresh.head = 0;
      fresh.filtering = false;
    }
    Track& tr = tracks_[k];
    tr.last_s = t_s;
    const double described_s = std::isnan(r.time_s) ? t_s : r.time_s;
    // A report older than max_age_s at the update is stale: it describes a motion no longer worth fitting.
    if (t_s - described_s > params_.max_age_s) continue;
    const auto axis3 = [](double h, double v) { return std::array<double, 3>{h, h, v}; };
    const double nav_p = params_.nav_position_sigma_m, nav_v = params_.nav_velocity_sigma_mps;
    const double rph = axisSigma(r.position_sigma_h_m, r.position_sigma_v_m, nav_p, params_.position_sigma_m);
    const double rpv = axisSigma(r.position_sigma_v_m, r.position_sigma_h_m, nav_p, params_.position_sigma_m);
    const double rvh = axisSigma(r.velocity_sigma_h_mps, r.velocity_sigma_v_mps, nav_v, params_.velocity_sigma_mps);
    const double rvv = axisSigma(r.velocity_sigma_v_mps, r.velocity_sigma_h_mps, nav_v, params_.velocity_sigma_mps);
    const Report report{described_s, r.position_m, r.velocity_mps, headingOf(r.velocity_mps),
                        std::sqrt(r.velocity_mps.x() * r.velocity_mps.x() + r.velocity_mps.y() * r.velocity_mps.y()),
                        reportSigma(r.position_sigma_h_m, r.position_sigma_v_m, nav_p, params_.position_sigma_m),
                        reportSigma(r.velocity_sigma_h_mps, r.velocity_sigma_v_mps, nav_v, params_.velocity_sigma_mps),
                        axis3(rph, rpv),
                        axis3(params_.position_correlation_s > 0.0 ? 0.0 : rph, params_.position_correlation_s > 0.0 ? 0.0 : rpv),
                        axis3(rvh, rvv)};
    const bool noisy = isNoisy(report);
    const std::size_t cap = tr.ring.size();
    auto slot = [&](std::size_t age) { return (tr.head + cap - age) % cap; };
    if (tr.count > 0 && !(described_s > tr.ring[tr.head].t_s)) {
      // Held again (the same time), or out of order: an older report goes in at its time, and the filter re-runs
      // from the state after the newest report before it. Older than every report held: nothing to restart from.
      std::size_t j = 0;
      while (j < tr.count && tr.ring[slot(j)].t_s > described_s) ++j;
      if (j == 0 || j == tr.count || tr.ring[slot(j)].t_s == described_s) continue;
      // The filter's state after the report just before the new one (age j now, j + 1 after the shift), read before
      // the shift: with the ring full and j = window - 1 the shift drops that report and its slot. It has a state
      // only when it was noisy (an exact report has none: the next noisy one starts the filter).
      bool chained = isNoisy(tr.ring[slot(j)]);
      if (chained) unpack(tr.after[slot(j)], work);
      for (std::size_t a = 0; a < j; ++a) {
        tr.ring[(slot(a) + 1) % cap] = tr.ring[slot(a)];
        tr.after[(slot(a) + 1) % cap] = tr.after[slot(a)];
      }
      tr.head = (tr.head + 1) % cap;
      tr.count = std::min(tr.count + 1, cap);
      tr.ring[slot(j)] = report;
      // Re-filter through the new report and every newer one as they would have been filtered in time order: a noisy
      // report steps the filter on from the one before it when that one was noisy, else starts it; an exact one ends
      // the run.
      for (std::size_t a = j + 1; a-- > 0;) {
        const Report& q = tr.ring[slot(a)];
        if (!isNoisy(q)) {
          chained = false;
          continue;
        }
        if (chained) {
          filterStep(work, q);
          pack(work, tr.after[slot(a)]);
        } else {
          filterStart(work, q);
          tr.after[slot(a)] = q;  // filterStart(q), kept as the report (pack)
        }
        chained = true;
      }
      continue;
    }
    const std::size_t before = tr.head;
    tr.head = (tr.head + 1) % cap;
    tr.ring[tr.head] = report;
    tr.count = std::min(tr.count + 1, cap);
    if (noisy) {
      if (tr.filtering && tr.count > 1) {
        unpack(tr.after[before], work);
        filterStep(work, report);
        pack(work, tr.after[tr.head]);
      } else {
        tr.after[tr.head] = report;  // filterStart(report), kept as the report (pack)
      }
    }
    tr.filtering = noisy;
  }
  for (std::size_t i = 0; i < live_; ++i) {
    if (tracks_[i].filtering) {
      filterEstimate(tracks_[i], t_s, estimates_[i]);
    } else {
      fit(tracks_[i], estimates_[i]);
      carry(estimates_[i], t_s - estimates_[i].t_s);
    }
  }
  last_t_ = t_s;
}

void Tracker::fit(const Track& track, MotionEstimate& e) const noexcept {
  // The reports of the fit, newest first: within max_age_s of the newest.
  const std::size_t cap = track.ring.size();
  const Report& newest = track.ring[track.head];
  std::size_t m = 0;
  std::array<const Report*, kMaxWindow> rs{};
  for (std::size_t j = 0; j < track.count && j < rs.size(); ++j) {
    const Report& r = track.ring[(track.head + cap - j) % cap];
    if (newest.t_s - r.t_s > params_.max_age_s) break;
    rs[m++] = &r;
  }
  e = MotionEstimate{};
  e.id = track.id;
  e.t_s = newest.t_s;
  e.reports = static_cast<int>(m);
  // The window's largest report sigmas: zero only when every report is exact.
  double sp = 0.0, sv = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    sp = std::max(sp, rs[i]->sigma_p);
    sv = std::max(sv, rs[i]->sigma_v);
  }

  // ---- shape parameters from the velocity history (unweighted regressions in tau = t - t_newest) ----
  double w_sum = 0.0, tau_mean = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    w_sum += 1.0;
    tau_mean += rs[i]->t_s - newest.t_s;
  }
  tau_mean /= w_sum;
  double s_tt = 0.0;
  Vec3 v_mean = Vec3::Zero();
  for (std::size_t i = 0; i < m; ++i) {
    const double d = rs[i]->t_s - newest.t_s - tau_mean;
    s_tt += d * d;
    v_mean += rs[i]->v;
  }
  v_mean /= w_sum;
  // CA: velocity linear in time.
  Vec3 a = Vec3::Zero();
  if (m >= 2 && s_tt > 0.0) {
    for (std::size_t i = 0; i < m; ++i) a += (rs[i]->t_s - newest.t_s - tau_mean) * rs[i]->v;
    a /= s_tt;
  }
  // CT: the horizontal heading linear in time (unwrapped from the newest backwards), speed and climb constant.
  double w = 0.0, heading_mean = 0.0, speed_h = 0.0, climb = 0.0;
  {
    std::array<double, kMaxWindow> heading{};
    double previous = newest.heading_rad;
    for (std::size_t i = 0; i < m; ++i) {
      const double h = rs[i]->heading_rad;
      heading[i] = previous + wrapAngle(h - previous);
      previous = heading[i];
      heading_mean += heading[i];
      speed_h += rs[i]->speed_h_mps;
      climb += rs[i]->v.z();
    }
    heading_mean /= w_sum;
    speed_h /= w_sum;
    climb /= w_sum;
    if (m >= 2 && s_tt > 0.0) {
      for (std::size_t i = 0; i < m; ++i) w += (rs[i]->t_s - newest.t_s - tau_mean) * (heading[i] - heading_mean);
      w /= s_tt;
    }
    e.heading_rad = wrapAngle(heading_mean - w * tau_mean);
  }

  // ---- model test: residuals of each model's velocity history ----
  // Each residual in units of its report's sigma (floored), written as the residual squared times
  // (sigma / sigma_i)^2 with sigma the nominal: exactly the residual when the report has the nominal sigma.
  const double sigma = std::max(params_.velocity_sigma_mps, params_.sigma_floor_mps);
  std::array<double, kMotionModels> chi2{}, raw{};
  for (std::size_t i = 0; i < m; ++i) {
    const double tau = rs[i]->t_s - newest.t_s;
    const Vec3& v = rs[i]->v;
    const double sigma_i = std::max(rs[i]->sigma_v, params_.sigma_floor_mps);
    const double f = sigma_i == sigma ? 1.0 : (sigma / sigma_i) * (sigma / sigma_i);
    const double h = e.heading_rad + w * tau;
    const double r2[kMotionModels] = {(v - v_mean).squaredNorm(),
                                      (v - Vec3(speed_h * std::cos(h), speed_h * std::sin(h), climb)).squaredNorm(),
                                      (v - (v_mean + a * (tau - tau_mean))).squaredNorm()};
    for (std::size_t k = 0; k < kMotionModels; ++k) {
      chi2[k] += r2[k] * f;
      raw[k] += r2[k];
    }
  }
  double best = kInfinity;
  std::array<double, kMotionModels> score{};
  for (std::size_t k = 0; k < kMotionModels; ++k) {
    // A model with as many parameters as the window has velocity components' worth of constraints fits anything:
    // with one report only CV is identifiable.
    score[k] = (m >= 2 || k == 0) ? chi2[k] / (sigma * sigma) + 2.0 * kExtraParameters[k] : kInfinity;
    best = std::min(best, score[k]);
  }
  double total = 0.0;
  for (std::size_t k = 0; k < kMotionModels; ++k) {
    e.weight[k] = std::isfinite(score[k]) ? std::exp(-0.5 * (score[k] - best)) : 0.0;
    total += e.weight[k];
  }
  for (double& x : e.weight) x /= total;
  const std::size_t winner = static_cast<std::size_t>(std::max_element(e.weight.begin(), e.weight.end()) - e.weight.begin());

  // ---- the current state: every report carried forward to t_newest along the most plausible model, weighted by
  // how much its carried-forward state can be off (report noise grown over the age, plus an unmodelled manoeuvre).
  double wp_sum = 0.0, wv_sum = 0.0;
  std::array<double, kMaxWindow> var_p_of{};
  Vec3 p_acc = Vec3::Zero(), v_acc = Vec3::Zero(), vca_acc = Vec3::Zero();
  const double q = kUnmodelledAccelerationMps2;
  for (std::size_t i = 0; i < m; ++i) {
    const double age = newest.t_s - rs[i]->t_s;
    const Report& r = *rs[i];
    const double sp_i = r.sigma_p, sv_i = r.sigma_v;
    Vec3 p_fwd = r.p;
    switch (static_cast<MotionModel>(winner)) {
      case MotionModel::kConstantVelocity:
        p_fwd = r.p + r.v * age;
        break;
      case MotionModel::kConstantTurn:
        p_fwd = r.p + core::helixDisplacement(r.v, w, age);
        break;
      case MotionModel::kConstantAcceleration:
        p_fwd = r.p + r.v * age + 0.5 * age * age * a;
        break;
    }
    const double var_p = sp_i * sp_i + sv_i * sv_i * age * age + 0.25 * q * q * age * age * age * age + kAnchorFloorM * kAnchorFloorM;
    const double var_v = sv_i * sv_i + q * q * age * age + kAnchorFloorMps * kAnchorFloorMps;
    var_p_of[i] = var_p;
    p_acc += p_fwd / var_p;
    wp_sum += 1.0 / var_p;
    v_acc += r.v / var_v;  // CV: the velocity as reported
    vca_acc += (r.v + a * age) / var_v;
    wv_sum += 1.0 / var_v;
  }
  e.position_m = p_acc / wp_sum;
  e.velocity_mps = v_acc / wv_sum;
  e.ca_velocity_mps = vca_acc / wv_sum;
  e.acceleration_mps2 = a;
  e.acceleration_persistence_s = params_.acceleration_persistence_s;
  e.turn_rate_rad_s = w;
  e.horizontal_speed_mps = speed_h;
  e.climb_rate_mps = climb;
  // CT anchored on the newest heading and speed (exact for a helix; averaged as above for the speed).
  if (m >= 1) {
    double hs = 0.0, ws = 0.0, vz = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double age = newest.t_s - rs[i]->t_s;
      const double sv_i = rs[i]->sigma_v;
      const double var_v = sv_i * sv_i + q * q * age * age + kAnchorFloorMps * kAnchorFloorMps;
      hs += rs[i]->speed_h_mps / var_v;
      vz += rs[i]->v.z() / var_v;
      ws += 1.0 / var_v;
    }
    e.horizontal_speed_mps = hs / ws;
    e.climb_rate_mps = vz / ws;
  }

  // ---- the estimate's own uncertainty (zero with exact reports of a motion the models hold) ----
  e.position_sigma_m = (sp > 0.0 || sv > 0.0) ? std::sqrt(1.0 / wp_sum) : 0.0;
  if (params_.position_correlation_s > 0.0 && sp > 0.0) {
    // The weighted mean's variance with the reports' position errors correlated: sum_ij w_i w_j C_ij / W^2, C_ij =
    // rho_ij sp_i sp_j off the diagonal (rho = exp(-|t_i - t_j| / tau)), var_p_i on it.
    double var = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double w_i = 1.0 / var_p_of[i];
      var += w_i * w_i * var_p_of[i];
      for (std::size_t j = 0; j < i; ++j) {
        const double rho = std::exp(-std::abs(rs[i]->t_s - rs[j]->t_s) / params_.position_correlation_s);
        var += 2.0 * w_i / var_p_of[j] * rho * rs[i]->sigma_p * rs[j]->sigma_p;
      }
    }
    e.position_sigma_m = std::sqrt(var) / wp_sum;
  }
  e.velocity_sigma_mps = sv > 0.0 ? std::sqrt(1.0 / wv_sum) : 0.0;
  if (m >= 2 && s_tt > 0.0) {
    // The regression slope's standard error, with the velocity scatter about the most plausible model's fit: the
    // report noise, or, when larger, what no model explains (an intruder whose acceleration keeps changing). With
    // exact reports of a CV, CT or CA motion the residual is round-off and this is ~0. The residual is per velocity
    // component, over the fit's degrees of freedom (3 m values, at most 9 fitted).
    const double dof = std::max(1.0, 3.0 * static_cast<double>(m) - 3.0 - 3.0 * kExtraParameters[winner] / 3.0);
    const double residual = std::sqrt(raw[winner] / dof);
    e.acceleration_sigma_mps2 = std::max(sv, residual > kResidualRoundOffMps ? residual : 0.0) / std::sqrt(s_tt);
  }
}

// ---- the interacting-multiple-model filter ------------------------------------------------------------------------

void Tracker::filterStart(Imm& f, const Report& r) const noexcept {
  f.t_s = r.t_s;
  f.start_s = r.t_s;
  f.mu = mode_prior_;  // the stated prior: not manoeuvring with non_manoeuvring_probability
  const bool correlated = params_.position_correlation_s > 0.0;
  for (std::size_t m = 0; m < kMotionModels; ++m) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t h = k < 2 ? 0 : 1;
      // The manoeuvre's acceleration variance as the prior of CA's (CV has none; CT's is its turn rate's below).
      const double a_var = m == 2 ? jerk_density_[h] * params_.acceleration_persistence_s / 2.0 : 0.0;
      const double bias_var = correlated ? r.report_p[k] * r.report_p[k] : 0.0;
      const double white = r.white_p[k] * r.white_p[k];
      f.x[m][k] = Eigen::Vector4d(r.p[static_cast<Eigen::Index>(k)], r.v[static_cast<Eigen::Index>(k)], 0.0, 0.0);
      Eigen::Matrix4d& P = f.P[m][k];
      P.setZero();
      // p is the report less its correlated error b (estimated 0): p's error is b + white, b's is -b.
      P(0, 0) = white + bias_var;
      P(0, 3) = P(3, 0) = -bias_var;
      P(3, 3) = bias_var;
      P(1, 1) = r.sigma_v_axis[k] * r.sigma_v_axis[k];
      P(2, 2) = a_var;
    }
  }
  // CT: the same position, velocity and error; the turn rate 0 at the manoeuvre's prior, sigma_m / |v_h| (the
  // acceleration of CA's prior, across the track).
  const std::size_t kCt = 1;
  Eigen::Matrix4d Pa = f.P[kCt][0], Pb = f.P[kCt][1];
  Pa(2, 2) = Pb(2, 2) = jerk_density_[0] * params_.acceleration_persistence_s / 2.0;
  toTurn(f.x[kCt][0], Pa, f.x[kCt][1], Pb, a_max_h_, f.turn_x, f.turn_P);
  f.turn_P(kTw, kTw) = Pa(2, 2) / std::max(r.speed_h_mps * r.speed_h_mps, kTurnSpeedMinMps * kTurnSpeedMinMps);
}

void Tracker::filterPredict(const Imm& f, double dt, const std::array<double, 3>& bias_var, Imm& out) const noexcept {
  out = f;
  out.t_s = f.t_s + dt;
  if (!(dt > 0.0)) return;
  const double tau = params_.acceleration_persistence_s;
  constexpr std::size_t kCt = 1;
  // Markov switching: at a rate of 1 / tau the aircraft takes a new mode, drawn from the stated prior (not
  // manoeuvring with non_manoeuvring_probability, else turning or accelerating alike), which is then the stationary
  // distribution too: P(i -> j over dt) = [i = j] exp(-dt / tau) + (1 - exp(-dt / tau)) prior_j.
  const double stay = std::exp(-dt / tau), redraw = 1.0 - stay;
  const auto T = [&](std::size_t i, std::size_t j) { return (i == j ? stay : 0.0) + redraw * mode_prior_[j]; };
  std::array<double, kMotionModels> c{};
  for (std::size_t j = 0; j < kMotionModels; ++j)
    for (std::size_t i = 0; i < kMotionModels; ++i) c[j] += T(i, j) * f.mu[i];
  // The mixing weight of model i in model j's start (a model of prior 0 that nothing reaches keeps its own).
  const auto mix = [&](std::size_t i, std::size_t j) { return c[j] > 0.0 ? T(i, j) * f.mu[i] / c[j] : (i == j ? 1.0 : 0.0); };
  // Each model's state in the others' spaces: CT's horizontal as per-axis [p, v, a, b] (a = w x v), CV's and CA's
  // as CT's (w from their v and a).
  std::array<std::array<Eigen::Vector4d, 3>, kMotionModels> xs = f.x;
  std::array<std::array<Eigen::Matrix4d, 3>, kMotionModels> Ps = f.P;
  fromTurn(f.turn_x, f.turn_P, xs[kCt][0], Ps[kCt][0], xs[kCt][1], Ps[kCt][1]);
  std::array<TurnVector, kMotionModels> hs;
  std::array<TurnMatrix, kMotionModels> Phs;
  for (std::size_t i = 0; i < kMotionModels; ++i) {
    if (i == kCt) {
      hs[i] = f.turn_x;
      Phs[i] = f.turn_P;
    } else {
      toTurn(f.x[i][0], f.P[i][0], f.x[i][1], f.P[i][1], a_max_h_, hs[i], Phs[i]);
    }
  }
  // Mixing: each model starts from the mixture the switching gives it, in its own space.
  const bool correlated = params_.position_correlation_s > 0.0;
  const double bias_phi = correlated ? std::exp(-dt / params_.position_correlation_s) : 0.0;
  const double ca_em1 = std::expm1(-(dt / tau));
  for (std::size_t j = 0; j < kMotionModels; ++j) {
    const MotionModel m = static_cast<MotionModel>(j);
    for (std::size_t k = 0; k < 3; ++k) {
      if (j == kCt && k < 2) continue;  // CT's horizontal: its own space, below
      Eigen::Vector4d x0 = Eigen::Vector4d::Zero();
      for (std::size_t i = 0; i < kMotionModels; ++i) x0 += mix(i, j) * xs[i][k];
      Eigen::Matrix4d P0 = Eigen::Matrix4d::Zero();
      for (std::size_t i = 0; i < kMotionModels; ++i) {
        const Eigen::Vector4d d = xs[i][k] - x0;
        P0 += mix(i, j) * (Ps[i][k] + d * d.transpose());
      }
      const std::size_t h = k < 2 ? 0 : 1;
      const AxisModel am = axisModel(m, k == 2, dt, 0.0, tau, ca_em1, unmodelled_var_[h], jerk_density_[h], bias_phi, bias_var[k]);
      out.x[j][k] = am.F * x0;
      out.P[j][k] = am.F * P0 * am.F.transpose() + am.Q;
    }
  }
  TurnVector h0 = TurnVector::Zero();
  TurnMatrix Ph0 = TurnMatrix::Zero();
  for (std::size_t i = 0; i < kMotionModels; ++i) h0 += mix(i, kCt) * hs[i];
  for (std::size_t i = 0; i < kMotionModels; ++i) {
    const TurnVector d = hs[i] - h0;
    Ph0 += mix(i, kCt) * (Phs[i] + d * d.transpose());
  }
  turnPredict(h0, Ph0, dt, unmodelled_var_[0], turn_density_, bias_phi, bias_var[0]);
  out.turn_x = h0;
  out.turn_P = Ph0;
  out.mu = c;
}

void Tracker::filterStep(Imm& f, const Report& r) const noexcept {
  constexpr std::size_t kCt = 1;
  const bool correlated = params_.position_correlation_s > 0.0;
  std::array<double, 3> bias_var{};
  for (std::size_t k = 0; k < 3; ++k) bias_var[k] = correlated ? r.report_p[k] * r.report_p[k] : 0.0;
  Imm p;
  filterPredict(f, r.t_s - f.t_s, bias_var, p);
  std::array<double, kMotionModels> log_likelihood{};
  for (std::size_t j = 0; j < kMotionModels; ++j) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (j == kCt && k < 2) continue;  // CT's horizontal: its own update, below
      Eigen::Vector4d x = p.x[j][k];
      Eigen::Matrix4d P = p.P[j][k];
      // The report: z = [p + b, v] with white noise.
      const double nu_p = r.p[static_cast<Eigen::Index>(k)] - (x(0) + x(3));
      const double nu_v = r.v[static_cast<Eigen::Index>(k)] - x(1);
      Eigen::Matrix<double, 4, 2> PHt;
      PHt.col(0) = P.col(0) + P.col(3);
      PHt.col(1) = P.col(1);
      const double s00 = PHt(0, 0) + PHt(3, 0) + std::max(r.white_p[k] * r.white_p[k], kWhiteFloorM2);
      const double s01 = PHt(0, 1) + PHt(3, 1);
      const double s11 = PHt(1, 1) + r.sigma_v_axis[k] * r.sigma_v_axis[k] + kWhiteFloorM2;
      const double det = s00 * s11 - s01 * s01;
      const double i00 = s11 / det, i01 = -s01 / det, i11 = s00 / det;
      const double a0 = i00 * nu_p + i01 * nu_v, a1 = i01 * nu_p + i11 * nu_v;  // S^-1 nu
      x += PHt.col(0) * a0 + PHt.col(1) * a1;
      Eigen::Matrix2d Si;
      Si << i00, i01, i01, i11;
      P -= PHt * Si * PHt.transpose();
      f.x[j][k] = x;
      f.P[j][k] = 0.5 * (P + P.transpose());
      log_likelihood[j] += -0.5 * (nu_p * a0 + nu_v * a1 + std::log(det));
    }
  }
  {
    // CT's horizontal EKF update by z = [p_x + b_x, p_y + b_y, v_x, v_y].
    TurnVector h = p.turn_x;
    TurnMatrix Ph = p.turn_P;
    Eigen::Matrix<double, 4, 7> H = Eigen::Matrix<double, 4, 7>::Zero();
    H(0, 0) = H(0, 5) = H(1, 1) = H(1, 6) = H(2, 2) = H(3, 3) = 1.0;
    const Eigen::Vector4d z(r.p.x(), r.p.y(), r.v.x(), r.v.y());
    const Eigen::Vector4d nu = z - H * h;
    const Eigen::Matrix<double, 7, 4> PHt = Ph * H.transpose();
    Eigen::Matrix4d S = H * PHt;
    S(0, 0) += std::max(r.white_p[0] * r.white_p[0], kWhiteFloorM2);
    S(1, 1) += std::max(r.white_p[1] * r.white_p[1], kWhiteFloorM2);
    S(2, 2) += r.sigma_v_axis[0] * r.sigma_v_axis[0] + kWhiteFloorM2;
    S(3, 3) += r.sigma_v_axis[1] * r.sigma_v_axis[1] + kWhiteFloorM2;
    const Eigen::LDLT<Eigen::Matrix4d> ldlt(S);
    const Eigen::Vector4d Sinu = ldlt.solve(nu);
    h += PHt * Sinu;
    Ph -= PHt * ldlt.solve(PHt.transpose());
    clampTurnRate(h, a_max_h_);
    f.turn_x = h;
    f.turn_P = 0.5 * (Ph + Ph.transpose());
    log_likelihood[kCt] += -0.5 * (nu.dot(Sinu) + std::log(ldlt.vectorD().prod()));
  }
  const double best = *std::max_element(log_likelihood.begin(), log_likelihood.end());
  double total = 0.0;
  for (std::size_t j = 0; j < kMotionModels; ++j) {
    f.mu[j] = p.mu[j] * std::exp(log_likelihood[j] - best);
    total += f.mu[j];
  }
  for (double& mu : f.mu) mu /= total;
  f.t_s = r.t_s;
}

void Tracker::pack(const Imm& f, PackedImm& out) const noexcept {
  constexpr std::size_t kCt = 1;
  std::array<double, kPackedImm>& d = out.emplace<0>();
  std::size_t n = 0;
  d[n++] = f.t_s;
  d[n++] = f.start_s;
  for (double mu : f.mu) d[n++] = mu;
  const auto upper = [&](const auto& P) {
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      for (Eigen::Index j = i; j < P.cols(); ++j) {
        assert(P(i, j) == P(j, i) || std::isnan(P(i, j)));  // the filter's covariances are exactly symmetric
        d[n++] = P(i, j);
      }
  };
  for (std::size_t m = 0; m < kMotionModels; ++m) {
    for (std::size_t k = m == kCt ? 2 : 0; k < 3; ++k) {
      for (Eigen::Index i = 0; i < 4; ++i) d[n++] = f.x[m][k](i);
      upper(f.P[m][k]);
    }
  }
  for (Eigen::Index i = 0; i < 7; ++i) d[n++] = f.turn_x(i);
  upper(f.turn_P);
  assert(n == kPackedImm);
}

void Tracker::unpack(const PackedImm& in, Imm& f) const noexcept {
  constexpr std::size_t kCt = 1;
  if (const Report* start = std::get_if<Report>(&in)) {
    filterStart(f, *start);
    return;
  }
  const std::array<double, kPackedImm>& d = std::get<0>(in);
  std::size_t n = 0;
  f.t_s = d[n++];
  f.start_s = d[n++];
  for (double& mu : f.mu) mu = d[n++];
  const auto upper = [&](auto& P) {
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      for (Eigen::Index j = i; j < P.cols(); ++j) P(i, j) = P(j, i) = d[n++];
  };
  for (std::size_t m = 0; m < kMotionModels; ++m) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (m == kCt && k < 2) {  // not kept: never read (see PackedImm)
        f.x[m][k].setZero();
        f.P[m][k].setZero();
        continue;
      }
      for (Eigen::Index i = 0; i < 4; ++i) f.x[m][k](i) = d[n++];
      upper(f.P[m][k]);
    }
  }
  for (Eigen::Index i = 0; i < 7; ++i) f.turn_x(i) = d[n++];
  upper(f.turn_P);
}

double Tracker::manoeuvreCap(bool vertical, double tracked_s) const noexcept {
  return manoeuvre_var_[vertical ? 1 : 0] * -std::expm1(-2.0 * tracked_s / params_.acceleration_persistence_s);
}

void Tracker::capManoeuvre(Imm& f, double tracked_s) const noexcept {
  constexpr std::size_t kCa = 2;
  const double cap[2] = {manoeuvreCap(false, tracked_s), manoeuvreCap(true, tracked_s)};  // horizontal, vertical
  for (std::size_t k = 0; k < 3; ++k) {
    Eigen::Matrix4d& P = f.P[kCa][k];
    const double r = capRatio(P(2, 2), cap[k == 2 ? 1 : 0]);
    P.row(2) *= r;
    P.col(2) *= r;
  }
  // CT's turn rate: the same acceleration across the track, over |v_h|^2.
  const double v2 = std::max(f.turn_x(2) * f.turn_x(2) + f.turn_x(3) * f.turn_x(3), kTurnSpeedMinMps * kTurnSpeedMinMps);
  const double r = capRatio(f.turn_P(kTw, kTw), cap[0] / v2);
  f.turn_P.row(kTw) *= r;
  f.turn_P.col(kTw) *= r;
}

void Tracker::filterEstimate(const Track& track, double t_s, MotionEstimate& e) const noexcept {
  Imm imm;
  unpack(track.after[track.head], imm);
  const double age = t_s - imm.t_s;
  e = MotionEstimate{};
  e.id = track.id;
  e.t_s = imm.t_s;
  e.age_s = age;
  e.reports = static_cast<int>(track.count);
  e.filtered = true;
  e.acceleration_persistence_s = params_.acceleration_persistence_s;
  constexpr std::size_t kCv = 0, kCt = 1, kCa = 2;
  // The filter predicted from its newest report to the update, as a step would before the next report: the
  // models mixed by the switching over the age, each predicted (a turn entered since the report is in CT's state).
  // The manoeuvre the estimate holds (tracker.hpp, "Young tracks"): CA's acceleration and CT's turn rate no more
  // uncertain than a manoeuvre begun since first sight can have made them, capped at the newest report (so that the
  // prediction over the age does not carry the prior's acceleration into the velocity) and again at the update.
  e.tracked_s = t_s - imm.start_s;
  Imm& capped = imm;
  capManoeuvre(capped, imm.t_s - imm.start_s);
  Imm f;
  filterPredict(capped, age, {0.0, 0.0, 0.0}, f);
  e.weight = f.mu;
  std::array<std::array<Eigen::Vector4d, 3>, kMotionModels>& x = f.x;
  std::array<std::array<Eigen::Matrix4d, 3>, kMotionModels>& P = f.P;
  fromTurn(f.turn_x, f.turn_P, x[kCt][0], P[kCt][0], x[kCt][1], P[kCt][1]);
  auto position = [&](std::size_t j) { return Vec3(x[j][0](0), x[j][1](0), x[j][2](0)); };
  auto velocity = [&](std::size_t j) { return Vec3(x[j][0](1), x[j][1](1), x[j][2](1)); };
  e.position_m = position(kCv);
  e.velocity_mps = velocity(kCv);
  const Vec3 v_ct = velocity(kCt);
  e.heading_rad = std::atan2(v_ct.y(), v_ct.x());
  e.horizontal_speed_mps = std::hypot(v_ct.x(), v_ct.y());
  e.climb_rate_mps = v_ct.z();
  e.turn_rate_rad_s = f.turn_x(kTw);
  e.ct_offset_m = position(kCt) - e.position_m;
  e.ca_offset_m = position(kCa) - e.position_m;
  e.ca_velocity_mps = velocity(kCa);
  e.acceleration_mps2 = Vec3(x[kCa][0](2), x[kCa][1](2), x[kCa][2](2));
  // The spreads the tube grows from, the ownship's navigation error added (the geometry is relative).
  const double nav_p2 = params_.nav_position_sigma_m * params_.nav_position_sigma_m;
  const double nav_v2 = params_.nav_velocity_sigma_mps * params_.nav_velocity_sigma_mps;
  double pp = 0.0, vv = 0.0, aa = 0.0;
  const double cap[2] = {manoeuvreCap(false, e.tracked_s), manoeuvreCap(true, e.tracked_s)};  // horizontal, vertical
  for (std::size_t j = 0; j < kMotionModels; ++j) {
    for (std::size_t k = 0; k < 3; ++k) {
      const Eigen::Matrix4d& Q = P[j][k];
      MotionEstimate::Spread& q = e.spread[j][k];
      q = {Q(0, 0) + nav_p2, Q(0, 1), Q(1, 1) + nav_v2, Q(0, 2), Q(1, 2), Q(2, 2)};
      const double r = capRatio(q.aa, cap[k == 2 ? 1 : 0]);
      q.pa *= r;
      q.va *= r;
      q.aa *= r * r;
      if (j == kCv) {
        pp = std::max(pp, q.pp);
        vv = std::max(vv, q.vv);
      }
      if (j == kCa) aa = std::max(aa, q.aa);
    }
  }
  e.position_sigma_m = std::sqrt(pp);
  e.velocity_sigma_mps = std::sqrt(vv);
  e.acceleration_sigma_mps2 = std::sqrt(aa);
  e.turn_rate_sigma_rad_s = std::sqrt(std::max(f.turn_P(kTw, kTw), 0.0));
}

void Tracker::carry(MotionEstimate& e, double age_s) noexcept {
  e.age_s = age_s;
  if (!(age_s > 0.0)) return;  // perfect sensing: the estimate already describes the update's time
  // Each model carries its own state (the models part over the age); the sigmas grow as the tube would grow them
  // over the age, so the tube at s ahead of the update is the tube at age + s ahead of the report.
  Vec3 ct_p, ct_v, ca_p, ca_v;
  predictState(e, MotionModel::kConstantTurn, age_s, ct_p, ct_v);
  predictState(e, MotionModel::kConstantAcceleration, age_s, ca_p, ca_v);
  e.ca_velocity_mps = ca_v;
  e.acceleration_mps2 *= std::exp(-age_s / e.acceleration_persistence_s);
  e.heading_rad = wrapAngle(e.heading_rad + e.turn_rate_rad_s * age_s);
  e.position_m += e.velocity_mps * age_s;
  e.ct_offset_m = ct_p - e.position_m;
  e.ca_offset_m = ca_p - e.position_m;
  e.position_sigma_m += e.velocity_sigma_mps * age_s + 0.5 * e.acceleration_sigma_mps2 * age_s * age_s;
  e.velocity_sigma_mps += e.acceleration_sigma_mps2 * age_s;
}

void predictState(const MotionEstimate& e, MotionModel m, double s, Vec3& p, Vec3& v) noexcept {
  switch (m) {
    case MotionModel::kConstantVelocity:
      p = e.position_m + e.velocity_mps * s;
      v = e.velocity_mps;
      return;
    case MotionModel::kConstantTurn: {
      const Vec3 v0(e.horizontal_speed_mps * std::cos(e.heading_rad), e.horizontal_speed_mps * std::sin(e.heading_rad),
                    e.climb_rate_mps);
      p = e.position_m + e.ct_offset_m + core::helixDisplacement(v0, e.turn_rate_rad_s, s);
      v = core::turnedHorizontally(v0, e.turn_rate_rad_s * s);
      return;
    }
    case MotionModel::kConstantAcceleration: {
      // a(s) = a0 exp(-s / tau): v = v0 + a0 tau (1 - exp(-s / tau)), p = p0 + v0 s + a0 tau^2 (x - 1 + exp(-x)),
      // x = s / tau; the last bracket written with expm1 to keep its digits at small x (it is x^2 / 2 there).
      const double tau = e.acceleration_persistence_s;
      const double x = s / tau;
      const double em1 = std::expm1(-x);  // exp(-x) - 1
      p = e.position_m + e.ca_offset_m + e.ca_velocity_mps * s + (tau * tau * (x + em1)) * e.acceleration_mps2;
      v = e.ca_velocity_mps - (tau * em1) * e.acceleration_mps2;
      return;
    }
  }
}

}  // namespace deconflict::robust

// The tracker's filter checked for consistency, not assumed (issue 18): normalised estimation error squared (NEES)
// of the state and of the turn rate over seeded runs at each sensing preset, within the chi-square 95 % band, and
// the same test failing when the covariance is scaled by 2 or 0.5.
//
// The band of a mean NEES: a consistent filter's is the degrees of freedom, within the 95 % interval of the mean of
// that many runs. Where each run's NEES is chi-square (a Gaussian error: the state's), that interval is the
// chi-square band. The turn rate's is not: CT's estimate given CT is a Gaussian mixture collapsed (a turn entered a
// report or two before the decision, from CA at its acceleration or from CV at 0, is the tail), and its per-run NEES
// has a standard deviation of 1.9-3.6 where chi-square(1)'s is 1.41 (the test prints it): the mean of 2,000 runs then
// scatters by up to four times the chi-square band's width, a few tail runs deciding it (the 8,000 runs' first 2,061
// at adsb-poor gave 1.20, 1.6 of its own standard errors from 1; all of them 1.01). So the turn rate's band is the
// chi-square's widened to the spread its runs show (the mean's 95 % interval from the sample's standard deviation,
// never narrower than chi-square's), over 32,000 runs.
//
// The truth flies the filter's own process (axisTransition: the three models, Markov switching with a mean sojourn
// of acceleration_persistence_s, the process noise of the stated physical bounds), sampled every 0.1 s; the reports
// are the preset's: its sigmas (the radar's at the range), latency, update period with a random phase, dropouts,
// its correlated position error. The NEES is taken at one decision per run (independent runs): the state's of the
// IMM's mixture (the models' means and covariances weighted by their probabilities), 6 degrees of freedom (position
// and velocity per axis); the turn rate's (CT's estimate, given CT) over 8,000 runs of which those whose truth is in
// CT at the decision, 1 degree of freedom. CT's truth is a coordinated turn (a = w x v) whose w walks at
// turnAccelerationDensity / V^2; entering CT takes w from the acceleration (0 from CV).
#include <deconflict/robust/prediction.hpp>
#include <deconflict/robust/tracker.hpp>
#include <deconflict/sim/sensing.hpp>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <array>
#include <random>
#include <string>
#include <vector>

namespace deconflict::robust {
namespace {

constexpr double kTruthStepS = 0.1;
constexpr double kEvalS = 40.0;  // the decision the NEES is taken at (the track settled)
constexpr int kRuns = 1000;
constexpr int kTurnRuns = 32 * kRuns;  // about a quarter end in CT (its prior, (1 - P_0) / 2)

/// A report of the truth (p, v) described at `described` as sensing `s` gives it, with its stated sigmas: the position
/// error is `correlated` (per axis, in sigmas) when given, else white (three normal draws); then the velocity's three.
core::IntruderState report(const sim::Sensing& s, const Vec3& p, const Vec3& v, double described,
                           const std::array<double, 3>* correlated, std::mt19937_64& rng,
                           std::normal_distribution<double>& n01) {
  const double per_km = s.position_sigma_per_km_m * p.norm() / 1000.0;
  const double sh = s.position_sigma_h_m + per_km, sv = s.position_sigma_v_m + per_km;
  core::IntruderState r;
  r.id = 0;
  r.time_s = described;
  r.position_m = correlated != nullptr ? Vec3(p + Vec3(sh * (*correlated)[0], sh * (*correlated)[1], sv * (*correlated)[2]))
                                       : Vec3(p + Vec3(sh * n01(rng), sh * n01(rng), sv * n01(rng)));
  r.velocity_mps = v + Vec3(s.velocity_sigma_h_mps * n01(rng), s.velocity_sigma_h_mps * n01(rng),
                            s.velocity_sigma_v_mps * n01(rng));
  r.position_sigma_h_m = sh;
  r.position_sigma_v_m = sv;
  r.velocity_sigma_h_mps = s.velocity_sigma_h_mps;
  r.velocity_sigma_v_mps = s.velocity_sigma_v_mps;
  return r;
}

// Wilson-Hilferty: the chi-square quantile of dof d at the standard normal quantile z.
double chi2Quantile(double d, double z) {
  const double c = 2.0 / (9.0 * d);
  return d * std::pow(1.0 - c + z * std::sqrt(c), 3.0);
}

// The truth's turn rate, as the filter's CT takes it: (v x a)_z / |v_h|^2 within the stated bound a_max / |v_h|.
double turnRateOfTruth(const std::array<Eigen::Vector3d, 3>& x, const TrackerParams& tp) {
  const double v2 = x[0](1) * x[0](1) + x[1](1) * x[1](1);
  if (!(v2 > 1.0)) return 0.0;
  const double bound = manoeuvreAcceleration(tp) / std::sqrt(v2);
  return std::clamp((x[0](1) * x[1](2) - x[1](1) * x[0](2)) / v2, -bound, bound);
}

struct Nees {
  double state = 0.0;  // sum over runs
  int state_runs = 0;
  double turn = 0.0;
  double turn_squares = 0.0;  // sum of the squared per-run NEES (its spread)
  int turn_runs = 0;
};

// The covariance scales each test is run with: as it is, twice and half as large (the test must fail with those).
constexpr double kScales[3] = {1.0, 2.0, 0.5};

// NEES sums over seeded runs at preset `name`, the filter's covariance multiplied by each of kScales (the same
// runs). `turn`: kTurnRuns, on another seed, the turn rate's NEES over those whose truth is in CT at the
// decision (CT's estimate is the turn rate given CT: the truth may have entered the turn from CV, at w = 0, or from
// CA, at its acceleration's, as the filter's switching says).
std::array<Nees, 3> runPreset(const std::string& name, bool turn) {
  const sim::Sensing s = *sim::sensingPreset(name);
  TrackerParams tp;
  tp.position_correlation_s = s.position_correlation_s;
  const double period = s.updatePeriod(1.0);
  std::array<Nees, 3> result{};
  std::mt19937_64 rng(turn ? 7 : 1);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double tau = tp.acceleration_persistence_s;
  for (int run = 0; run < (turn ? kTurnRuns : kRuns); ++run) {
    Tracker tracker(tp, 1);
    // The truth: [p, v, a] per axis, a mode.
    std::array<Eigen::Vector3d, 3> x;
    x[0] = Eigen::Vector3d(3000.0 + 200.0 * n01(rng), -50.0 + 5.0 * n01(rng), 0.0);
    x[1] = Eigen::Vector3d(200.0 * n01(rng), 10.0 * n01(rng), 0.0);
    x[2] = Eigen::Vector3d(500.0, 2.0 * n01(rng), 0.0);
    // The mode from the filter's prior (not manoeuvring with P_0, else turning or accelerating alike), and a new
    // one from it at a rate of 1 / tau.
    const double p0 = tp.non_manoeuvring_probability;
    const auto draw = [&] {
      const double u = u01(rng);
      return u < p0 ? 0 : (u < 0.5 * (1.0 + p0) ? 1 : 2);
    };
    int mode = draw();
    if (mode != 0) {
      // A manoeuvre under way: its acceleration from the prior the filter starts with.
      for (int k = 0; k < 3; ++k) x[static_cast<std::size_t>(k)](2) = std::sqrt(manoeuvreAccelerationVariance(tp, k == 2)) * n01(rng);
    }
    // On the truth's grid, so that a report describes a truth sample (latencies are multiples of it too).
    const double phase = std::floor(u01(rng) * period / kTruthStepS) * kTruthStepS;
    std::array<double, 3> error{};  // the correlated report error, per axis, in sigmas
    for (double& e : error) e = n01(rng);
    long next_update = 0;
    // CT's turn rate, a state of its own while the truth turns: taken from the acceleration on entering CT (the
    // along-track part dropped: a coordinated turn holds its speed), then walking at turnAccelerationDensity / V^2.
    double w_turn = mode == 1 ? turnRateOfTruth(x, tp) : 0.0;
    core::IntruderState held;
    bool have = false;
    std::vector<std::array<Eigen::Vector3d, 3>> history;  // truth at every truth step (reports describe the past)
    history.push_back(x);
    const int steps_per_decision = static_cast<int>(std::lround(1.0 / kTruthStepS));
    for (int decision = 1; decision <= static_cast<int>(kEvalS); ++decision) {
      for (int i = 0; i < steps_per_decision; ++i) {
        if (u01(rng) < 1.0 - std::exp(-kTruthStepS / tau)) {
          const int next = draw();
          if (next == 1 && mode != 1) w_turn = turnRateOfTruth(x, tp);
          mode = next;
        }
        if (mode == 1) {
          x[0](2) = -w_turn * x[1](1);
          x[1](2) = w_turn * x[0](1);
        }
        for (int k = 0; k < 3; ++k) {
          const AxisTransition at = axisTransition(tp, static_cast<MotionModel>(mode), k == 2, kTruthStepS, w_turn);
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(at.Q);
          const Eigen::Vector3d n(n01(rng), n01(rng), n01(rng));
          const Eigen::Vector3d root = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
          x[static_cast<std::size_t>(k)] = at.F * x[static_cast<std::size_t>(k)] + es.eigenvectors() * root.cwiseProduct(n);
        }
        if (mode == 1) {
          // The turn rate's walk, and the acceleration it gives (a = w x v, vertically none: CT climbs steadily).
          const double v2 = x[0](1) * x[0](1) + x[1](1) * x[1](1);
          w_turn += std::sqrt(turnAccelerationDensity(tp) / v2 * kTruthStepS) * n01(rng);
          x[0](2) = -w_turn * x[1](1);
          x[1](2) = w_turn * x[0](1);
          x[2](2) = 0.0;
        }
        history.push_back(x);
      }
      const double t = decision;
      // Updates up to t: each describes the truth a latency earlier.
      while (phase + static_cast<double>(next_update) * period <= t + 1e-9) {
        const double u = phase + static_cast<double>(next_update) * period;
        const double phi = s.position_correlation_s > 0.0 ? std::exp(-period / s.position_correlation_s) : 0.0;
        for (double& e : error) e = phi * e + std::sqrt(1.0 - phi * phi) * n01(rng);
        ++next_update;
        const double described = u - s.latency_s;
        if (described < 0.0 || u01(rng) < s.dropout_probability) continue;
        const auto& xt = history[static_cast<std::size_t>(std::lround(described / kTruthStepS))];
        const Vec3 p(xt[0](0), xt[1](0), xt[2](0)), v(xt[0](1), xt[1](1), xt[2](1));
        held = report(s, p, v, described, s.position_correlation_s > 0.0 ? &error : nullptr, rng, n01);
        have = true;
      }
      if (have && t - held.time_s > s.validity_s) have = false;
      tracker.update(t, have ? std::vector{held} : std::vector<core::IntruderState>{});
    }
    const MotionEstimate* e = tracker.find(0);
    if (e == nullptr || !e->filtered || e->reports < 3) continue;
    // The mixture per axis: [p, v] of each model, weighted.
    const Vec3 p_of[3] = {e->position_m, e->position_m + e->ct_offset_m, e->position_m + e->ca_offset_m};
    const Vec3 v_of[3] = {e->velocity_mps,
                          Vec3(e->horizontal_speed_mps * std::cos(e->heading_rad),
                               e->horizontal_speed_mps * std::sin(e->heading_rad), e->climb_rate_mps),
                          e->ca_velocity_mps};
    for (std::size_t si = 0; si < 3; ++si) {
      const double scale = kScales[si];
      Nees& out = result[si];
      double nees = 0.0;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector2d mean = Eigen::Vector2d::Zero();
        for (int m = 0; m < 3; ++m) mean += e->weight[static_cast<std::size_t>(m)] * Eigen::Vector2d(p_of[m](k), v_of[m](k));
        Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
        for (int m = 0; m < 3; ++m) {
          const MotionEstimate::Spread& q = e->spread[static_cast<std::size_t>(m)][static_cast<std::size_t>(k)];
          Eigen::Matrix2d Pm;
          Pm << q.pp, q.pv, q.pv, q.vv;
          const Eigen::Vector2d d = Eigen::Vector2d(p_of[m](k), v_of[m](k)) - mean;
          P += e->weight[static_cast<std::size_t>(m)] * (Pm + d * d.transpose());
        }
        P *= scale;
        const Eigen::Vector2d err = mean - Eigen::Vector2d(x[static_cast<std::size_t>(k)](0), x[static_cast<std::size_t>(k)](1));
        nees += err.dot(P.ldlt().solve(err));
      }
      out.state += nees;
      ++out.state_runs;
      if (turn && mode == 1 && e->turn_rate_sigma_rad_s > 0.0) {
        const double d = e->turn_rate_rad_s - w_turn;
        const double nees = d * d / (scale * e->turn_rate_sigma_rad_s * e->turn_rate_sigma_rad_s);
        out.turn += nees;
        out.turn_squares += nees * nees;
        ++out.turn_runs;
      }
    }
  }
  return result;
}

constexpr double kZ95 = 1.959963984540054;

// Whether a NEES sum over `runs` runs of `dof` each is inside the two-sided chi-square 95 % band.
bool inBand(double sum, int runs, double dof) {
  const double d = dof * runs;
  return sum >= chi2Quantile(d, -kZ95) && sum <= chi2Quantile(d, kZ95);
}

// The turn rate's band (the file's header): [1 - h, 1 + h] for the mean of `runs` per-run NEES of 1 degree of
// freedom, h = z95 max(s, sqrt(2)) / sqrt(runs), s the per-run NEES's sample standard deviation; or chi-square's band
// where that is wider (it is asymmetric).
struct Band {
  double mean, sd;  // of the per-run NEES
  double lo, hi;
};
Band turnBand(double sum, double squares, int runs) {
  const double n = runs, mean = sum / n;
  const double sd = std::sqrt(std::max(0.0, (squares - n * mean * mean) / (n - 1.0)));
  const double h = kZ95 * std::max(sd, std::sqrt(2.0)) / std::sqrt(n);
  return {mean, sd, std::min(1.0 - h, chi2Quantile(n, -kZ95) / n), std::max(1.0 + h, chi2Quantile(n, kZ95) / n)};
}

class Consistency : public ::testing::TestWithParam<std::string> {};

TEST_P(Consistency, StateNeesIsInTheChiSquareBandAndFailsAtTwiceOrHalfTheCovariance) {
  const std::array<Nees, 3> r = runPreset(GetParam(), false);
  const Nees& ok = r[0];
  ASSERT_GT(ok.state_runs, kRuns * 9 / 10);
  std::printf("%s: mean state NEES %.3f of 6 over %d runs (x2: %.3f, x0.5: %.3f)\n", GetParam().c_str(),
              ok.state / ok.state_runs, ok.state_runs, r[1].state / r[1].state_runs, r[2].state / r[2].state_runs);
  EXPECT_TRUE(inBand(ok.state, ok.state_runs, 6.0))
      << GetParam() << ": mean NEES " << ok.state / ok.state_runs << " of 6 over " << ok.state_runs << " runs";
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_FALSE(inBand(r[i].state, r[i].state_runs, 6.0))
        << GetParam() << " with the covariance x" << kScales[i] << ": mean NEES " << r[i].state / r[i].state_runs;
  }
}

TEST_P(Consistency, TurnRateNeesIsInItsBandAndFailsAtTwiceOrHalfTheVariance) {
  const std::array<Nees, 3> r = runPreset(GetParam(), true);
  ASSERT_GT(r[0].turn_runs, kTurnRuns / 5);  // about a quarter ends in CT (its prior, (1 - P_0) / 2)
  for (std::size_t i = 0; i < 3; ++i) {
    const Nees& q = r[i];
    const Band band = turnBand(q.turn, q.turn_squares, q.turn_runs);
    const double mean = band.mean, sd = band.sd;
    std::printf("%s, variance x%.1f: mean turn-rate NEES %.3f of 1 (per-run sd %.2f) over %d runs, band [%.3f, %.3f] "
                "(chi-square's [%.3f, %.3f])\n", GetParam().c_str(), kScales[i], mean, sd, q.turn_runs, band.lo, band.hi,
                chi2Quantile(q.turn_runs, -kZ95) / q.turn_runs, chi2Quantile(q.turn_runs, kZ95) / q.turn_runs);
    const bool inside = mean >= band.lo && mean <= band.hi;
    if (i == 0) {
      EXPECT_TRUE(inside) << GetParam() << ": mean turn-rate NEES " << mean << " outside [" << band.lo << ", " << band.hi << "]";
    } else {
      EXPECT_FALSE(inside) << GetParam() << " with the variance x" << kScales[i] << ": mean NEES " << mean << " inside ["
                           << band.lo << ", " << band.hi << "]";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, Consistency,
                         ::testing::Values("adsb-good", "adsb-poor", "radar", "adsb-good-correlated"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// The mean tube radius of each model 30 s ahead (its k from its probability) over 200 seeded straight tracks at
// `name`, `seen_s` after first sight, and the mean probabilities.
struct TubeWidths {
  std::array<double, 3> radius{}, mu{};
};
TubeWidths straightTrackTubes(const std::string& name, int seen_s) {
  const sim::Sensing s = *sim::sensingPreset(name);
  const TrackerParams tp;
  const double period = s.updatePeriod(1.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  constexpr int kTracks = 200;
  TubeWidths out;
  for (int run = 0; run < kTracks; ++run) {
    Tracker tracker(tp, 1);
    core::IntruderState held;
    bool have = false;
    double next = 0.0;
    for (int d = 1; d <= seen_s; ++d) {
      const double t = d;
      while (next <= t + 1e-9) {
        const double described = next - s.latency_s;
        next += period;
        if (described < 0.0) continue;
        const Vec3 p(3000.0 - 50.0 * described, 0.0, 500.0), v(-50.0, 0.0, 0.0);
        held = report(s, p, v, described, nullptr, rng, n01);
        have = true;
      }
      tracker.update(t, have ? std::vector{held} : std::vector<core::IntruderState>{});
    }
    const MotionEstimate* e = tracker.find(0);
    if (e == nullptr) continue;
    for (std::size_t m = 0; m < 3; ++m) {
      TubeParams tube;
      tube.sigma_scale = allocatedSigmaScale(TubeParams{}.sigma_scale, e->weight[m]);
      out.radius[m] += tubeRadius(tube, *e, static_cast<MotionModel>(m), 30.0).r_m / kTracks;
      out.mu[m] += e->weight[m] / kTracks;
    }
  }
  return out;
}

// A settled straight track's turn tube is about as narrow as its straight one: CT knows the turn rate it does not
// fly. The first IMM (main at 60dc271, CT's acceleration two free components walking at a_u) fails it at every
// preset: 456 / 570 / 793 m against CV's 201 / 232 / 283 m at adsb-good / radar / adsb-poor; this one 270 / 322 / 409.
TEST(TrackerTubes, ASettledStraightTrackHasATurnTubeNearlyAsNarrowAsItsStraightOne) {
  for (const char* name : {"adsb-good", "radar", "adsb-poor"}) {
    for (int seen_s : {3, 40}) {
      const TubeWidths w = straightTrackTubes(name, seen_s);
      std::printf("%s, %d s after first sight: tube radius 30 s ahead CV %.0f m, CT %.0f m, CA %.0f m; mu %.2f %.2f %.2f\n",
                  name, seen_s, w.radius[0], w.radius[1], w.radius[2], w.mu[0], w.mu[1], w.mu[2]);
      if (seen_s == 40) {
        EXPECT_LT(w.radius[1], 1.5 * w.radius[0]) << name << ": CT " << w.radius[1] << " m, CV " << w.radius[0] << " m";
      }
    }
  }
}

// A young track's manoeuvre (tracker.hpp, "Young tracks"): at every update of seeded tracks at each preset, flying
// straight, turning at 3 deg/s or accelerating along the track at 1 m/s^2, CT's and CA's acceleration variance per
// axis (the spread the tube grows from) is within what a manoeuvre begun since first sight can have built, Singer's
// sigma_m^2 (1 - exp(-2 T / tau)), T = tracked_s the time since the first report's; the spread stays positive
// semi-definite; on the filter's first sight at the update's own time (no latency) it is 0, so CT's and CA's tubes are
// CV's (perfect sensing's one-report fit is CV alone); settled (40 s) the cap does not bind, so nothing changes there
// (TrackerTubes above: the same widths as before the cap). Without the cap the first update of every noisy track has
// sigma_m^2 = 5.3 m^2/s^4 there and the test fails.
TEST(TrackerYoung, AYoungTracksManoeuvreIsNoMoreUncertainThanOneBegunSinceFirstSight) {
  const TrackerParams tp;
  const double tau = tp.acceleration_persistence_s;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int checked = 0, capped_at_first_sight = 0, settled_free = 0;
  for (const char* name : {"adsb-good", "radar", "adsb-poor", "adsb-good-correlated"}) {
    const sim::Sensing s = *sim::sensingPreset(name);
    TrackerParams p = tp;
    p.position_correlation_s = s.position_correlation_s;
    const double period = s.updatePeriod(1.0);
    for (int run = 0; run < 60; ++run) {
      const int kind = run % 3;  // straight, turning, accelerating
      Tracker tracker(p, 1);
      // Half the runs without latency and in phase with the updates: the first report describes the update's time.
      const bool no_latency = run % 2 == 0;
      const double latency = no_latency ? 0.0 : s.latency_s;
      double next = no_latency ? 1.0 : std::floor(u01(rng) * period * 10.0) / 10.0;
      double first = std::numeric_limits<double>::quiet_NaN();
      for (int d = 1; d <= 40; ++d) {
        const double t = d;
        std::vector<core::IntruderState> seen;
        while (next <= t + 1e-9) {
          const double described = next - latency;
          next += period;
          if (described < 0.0) continue;
          const double w = kind == 1 ? 3.0 * std::numbers::pi / 180.0 : 0.0;
          const double a = kind == 2 ? 1.0 : 0.0;
          const double speed = 50.0 + a * described;
          const Vec3 v(-speed * std::cos(w * described), -speed * std::sin(w * described), 0.0);
          const Vec3 p0 = w > 0.0 ? Vec3(3000.0 - 50.0 * std::sin(w * described) / w,
                                         -50.0 * (1.0 - std::cos(w * described)) / w, 500.0)
                                  : Vec3(3000.0 - 50.0 * described - 0.5 * a * described * described, 0.0, 500.0);
          seen.assign(1, report(s, p0, v, described, nullptr, rng, n01));  // the newest of the update's
        }
        if (std::isnan(first) && !seen.empty()) first = seen[0].time_s;
        tracker.update(t, seen);
        const MotionEstimate* e = tracker.find(0);
        if (e == nullptr) continue;
        ASSERT_TRUE(e->filtered) << name;
        ASSERT_NEAR(e->tracked_s, t - first, 1e-12) << name << " run " << run << " at " << t;
        for (std::size_t m : {std::size_t{1}, std::size_t{2}}) {
          for (std::size_t k = 0; k < 3; ++k) {
            const MotionEstimate::Spread& q = e->spread[m][k];
            const double cap = manoeuvreAccelerationVariance(p, k == 2) * -std::expm1(-2.0 * e->tracked_s / tau);
            ASSERT_LE(q.aa, cap * (1.0 + 1e-12) + 1e-15) << name << " model " << m << " axis " << k << " at " << t;
            Eigen::Matrix3d S;
            S << q.pp, q.pv, q.pa, q.pv, q.vv, q.va, q.pa, q.va, q.aa;
            const double least = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues().minCoeff();
            ASSERT_GE(least, -1e-9 * S.norm()) << name << " model " << m << " axis " << k << " at " << t;
            if (e->tracked_s == 0.0) {
              ASSERT_EQ(q.aa, 0.0);
              ++capped_at_first_sight;
            }
            if (e->tracked_s >= 39.0 && q.aa < 0.5 * cap) ++settled_free;
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_EQ(capped_at_first_sight, 4 * 30 * 6);  // every run without latency: its first update, 2 models x 3 axes
  EXPECT_GT(settled_free, 100);
  EXPECT_GT(checked, 50000);
}

}  // namespace
}  // namespace deconflict::robust


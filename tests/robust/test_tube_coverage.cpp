// The tube's coverage measured, not assumed (issue 18: "the tube grows from the filter's covariance and the models'
// probabilities, so that it is as wide as the uncertainty, not wider"): over seeded encounters of the default model
// flown by the sensing presets' own sensor (sim::Sensor: their sigmas, latency, update period, dropouts, correlated
// errors, the ownship's navigation error), es-robust's tracker with the parameters es-robust gives it, and at each
// decision the prediction set es-robust's planner builds (inPredictionSet, predictIntruder): the fraction of true
// intruder positions s seconds ahead, relative to the ownship's navigation estimate, that fall inside the union of
// the members' tubes, against 1 - alpha, alpha = P(|N(0,1)| > k) the miss budget the models share.
#include <deconflict/encounters/generator.hpp>
#include <deconflict/robust/planner.hpp>
#include <deconflict/robust/prediction.hpp>
#include <deconflict/robust/tracker.hpp>
#include <deconflict/sim/sensing.hpp>
#include <deconflict/strategies/es_robust.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace deconflict::robust {
namespace {

using sim::OwnshipSpec;

constexpr std::array<double, 6> kLookaheadS = {5.0, 10.0, 20.0, 30.0, 45.0, 60.0};
// The tube's radius as it is, twice and half as wide (the test must fail with those), and 0.9 and 0.8 of it.
constexpr std::array<double, 5> kScales = {1.0, 2.0, 0.5, 0.9, 0.8};
constexpr double kHorizonS = 60.0;
constexpr double kDecisionEveryS = 5.0;

// The scripted intruders' past, as the engine's sensor sees it (sim::trueIntruderState, still air).
class ScriptedTruth final : public sim::TruthSource {
 public:
  explicit ScriptedTruth(const std::vector<sim::IntruderSpec>& intruders) : intruders_(intruders) {}
  void stateAt(int id, double t_s, const core::IntruderState&, double, core::IntruderState& out) const noexcept override {
    sim::trueIntruderState(intruders_[static_cast<std::size_t>(id)].motion, nullptr, t_s, out);
  }

 private:
  const std::vector<sim::IntruderSpec>& intruders_;
};

struct Coverage {
  // Per look-ahead: cases, and those inside the union of the set's tubes with the radius scaled by kScales[i]
  // (a 3-D ball: what clearance needs), and inside along one axis (the normal quantile's promise, per axis).
  std::array<long, kLookaheadS.size()> cases{};
  std::array<std::array<long, kLookaheadS.size()>, kScales.size()> inside{};
  std::array<long, kLookaheadS.size()> inside_axis{};
  std::array<double, kLookaheadS.size()> radius{};   // sum of the widest member's radius
  std::array<double, kLookaheadS.size()> error{};    // sum of the nearest member's error
  double alpha = 0.0;
  // Diagnostics at 30 s ahead, per intruder motion kind and young (decision <= 15 s) / settled: cases, inside,
  // the widest member's radius, the nearest member's error, and per model its radius (0 out of the set) and mu.
  struct Kind {
    long cases = 0, inside = 0;
    double widest = 0.0, nearest = 0.0;
    std::array<double, kMotionModels> r{}, mu{};
    std::array<long, kMotionModels> members{};
  };
  std::array<std::array<Kind, 2>, encounters::kMotionTypeCount> kind{};
};

// Flies `encounters` default encounters (seed `seed`) under preset `name` and measures the set's coverage at
// decisions every kDecisionEveryS of filtered tracks.
Coverage measure(const std::string& name, int encounters, std::uint64_t seed) {
  encounters::EncounterModel model;
  model.sensing = *sim::sensingPreset(name);
  strategies::StrategyContext context;
  context.sensor_accuracy = sim::nominalAccuracy(model.sensing);
  const strategies::EsRobustParams params = strategies::EsRobustParams::fromContext(context);
  const TubeParams& tube = params.tube;
  const std::size_t nodes = static_cast<std::size_t>(kHorizonS / params.planner.node_spacing_s) + 1;
  NodeTables tables;
  tables.build(nodes, params.planner.node_spacing_s, params.tracker.acceleration_persistence_s, tube);
  std::array<IntruderPrediction, kMotionModels> set;
  for (IntruderPrediction& p : set) {
    p.path = SampledPath(nodes, params.planner.node_spacing_s);
    p.tube.resize(nodes);
  }
  Coverage out;
  out.alpha = std::erfc(tube.sigma_scale / std::sqrt(2.0));
  for (int index = 0; index < encounters; ++index) {
    const encounters::Encounter enc = encounters::generateEncounter(model, seed, static_cast<std::uint64_t>(index));
    const std::vector<sim::IntruderSpec>& intruders = enc.scenario.intruders;
    const double t_sam = enc.scenario.t_sam_s;
    const ScriptedTruth truth(intruders);
    sim::Sensor sensor(model.sensing, enc.scenario.seed, intruders.size(), truth, t_sam, 0.0);
    Tracker tracker(params.tracker, intruders.size());
    std::vector<core::IntruderState> now(intruders.size());
    const OwnshipSpec& o = enc.scenario.ownship;
    const core::PlannedPath plan(o.position_m, o.velocity_mps, o.heading_rate_rad_s);  // the ownship flies its plan
    const long samples = std::lround(enc.scenario.duration_s / t_sam);
    for (long k = 1; k <= samples; ++k) {
      const double t = static_cast<double>(k) * t_sam;
      for (std::size_t i = 0; i < intruders.size(); ++i) {
        sim::trueIntruderState(intruders[i].motion, nullptr, t, now[i]);
        now[i].id = static_cast<int>(i);
        now[i].time_s = t;
      }
      // The ownship's navigation error enters the relative geometry (its plan position the radar's range).
      const Vec3 own = plan.positionAt(t);
      const core::OwnshipState nav = sensor.navigation(k, Vec3::Zero(), Vec3::Zero());
      tracker.update(t, sensor.observe(t, own, now));
      if (std::fmod(t, kDecisionEveryS) != 0.0) continue;
      for (const MotionEstimate& e : tracker.estimates()) {
        if (!e.filtered) continue;
        std::size_t members = 0;
        for (std::size_t m = 0; m < kMotionModels; ++m) {
          if (!inPredictionSet(e, static_cast<MotionModel>(m), params.planner.model_weight_min)) continue;
          predictIntruder(e, static_cast<MotionModel>(m), tube, tables, nodes, set[members++]);
        }
        for (std::size_t j = 0; j < kLookaheadS.size(); ++j) {
          const double s = kLookaheadS[j];
          const std::size_t node = static_cast<std::size_t>(std::lround(s / params.planner.node_spacing_s));
          core::IntruderState future;
          sim::trueIntruderState(intruders[static_cast<std::size_t>(e.id)].motion, nullptr, t + s, future);
          // The planner's relative geometry: intruder prediction less the ownship's, the ownship's from its estimate.
          const Vec3 own_error = nav.position_m + nav.velocity_mps * s;
          ++out.cases[j];
          std::array<bool, kScales.size()> in{};
          bool in_axis = false;
          double widest = 0.0, nearest = 1e300;
          for (std::size_t m = 0; m < members; ++m) {
            const Vec3 err = future.position_m - (set[m].path.position(node) - own_error);
            const double r = set[m].tube[node].r_m;
            for (std::size_t i = 0; i < kScales.size(); ++i) in[i] = in[i] || err.norm() <= kScales[i] * r;
            in_axis = in_axis || err.cwiseAbs().maxCoeff() <= r;
            widest = std::max(widest, r);
            nearest = std::min(nearest, err.norm());
          }
          for (std::size_t i = 0; i < kScales.size(); ++i) out.inside[i][j] += in[i] ? 1 : 0;
          out.inside_axis[j] += in_axis ? 1 : 0;
          out.radius[j] += widest;
          out.error[j] += nearest;
          if (s == 30.0) {
            Coverage::Kind& kd = out.kind[static_cast<std::size_t>(enc.draws[static_cast<std::size_t>(e.id)].motion)][t > 15.0 ? 1 : 0];
            ++kd.cases;
            kd.inside += in[0] ? 1 : 0;
            kd.widest += widest;
            kd.nearest += nearest;
            for (std::size_t m = 0; m < members; ++m) {
              const std::size_t mm = static_cast<std::size_t>(set[m].model);
              kd.r[mm] += set[m].tube[node].r_m;
              ++kd.members[mm];
            }
            for (std::size_t m = 0; m < kMotionModels; ++m) kd.mu[m] += e.weight[m];
          }
        }
      }
    }
  }
  return out;
}

void print(const std::string& name, const Coverage& c) {
  std::printf("%s: nominal %.4f\n", name.c_str(), 1.0 - c.alpha);
  for (std::size_t j = 0; j < kLookaheadS.size(); ++j) {
    const double n = static_cast<double>(c.cases[j]);
    std::printf("  %2.0f s ahead: %6ld cases, inside %.4f (x2 %.4f, x0.9 %.4f, x0.8 %.4f, x0.5 %.4f), inside on every axis %.4f; "
                "widest member %6.1f m, nearest member's error %6.1f m\n",
                kLookaheadS[j], c.cases[j], c.inside[0][j] / n, c.inside[1][j] / n, c.inside[3][j] / n, c.inside[4][j] / n,
                c.inside[2][j] / n, c.inside_axis[j] / n, c.radius[j] / n, c.error[j] / n);
  }
  for (std::size_t k = 0; k < encounters::kMotionTypeCount; ++k) {
    for (int a = 0; a < 2; ++a) {
      const Coverage::Kind& kd = c.kind[k][static_cast<std::size_t>(a)];
      if (kd.cases == 0) continue;
      const double n = static_cast<double>(kd.cases);
      std::printf("  30 s, %-21s %-7s: %6ld cases, inside %.4f, widest %6.1f m, nearest error %6.1f m; r CV/CT/CA %6.1f %6.1f %6.1f (in set %.2f %.2f %.2f), mu %.2f %.2f %.2f\n",
                  std::string(encounters::toString(static_cast<encounters::MotionType>(k))).c_str(), a ? "settled" : "young",
                  kd.cases, kd.inside / n, kd.widest / n, kd.nearest / n,
                  kd.r[0] / std::max<long>(1, kd.members[0]), kd.r[1] / std::max<long>(1, kd.members[1]),
                  kd.r[2] / std::max<long>(1, kd.members[2]), kd.members[0] / n, kd.members[1] / n, kd.members[2] / n,
                  kd.mu[0] / n, kd.mu[1] / n, kd.mu[2] / n);
    }
  }
}

class TubeCoverage : public ::testing::TestWithParam<std::string> {};

// The miss rate of the tube scaled by kScales[i], over every look-ahead of kLookaheadS.
double missRate(const Coverage& c, std::size_t scale) {
  long cases = 0, inside = 0;
  for (std::size_t j = 0; j < kLookaheadS.size(); ++j) {
    cases += c.cases[j];
    inside += c.inside[scale][j];
  }
  return 1.0 - static_cast<double>(inside) / static_cast<double>(cases);
}

// As wide as the uncertainty, not wider: over 2,000 seeded default encounters per preset (about 60,000 decisions
// of filtered tracks, each checked 5-60 s ahead) the set's tube misses the true intruder position within a factor
// of two of its budget alpha (4.55 % at k = 2); twice as wide it misses less than alpha / 2, half as wide more than
// 2 alpha. Measured (main at 1b63056): misses 5.7 / 3.1 / 4.8 / 5.8 % at adsb-good / adsb-poor / radar /
// adsb-good-correlated, 1.1 / 0.1 / 0.5 / 1.1 % twice as wide, 27-29 % half as wide (docs/safety.md, "Path deviation
// and nuisance under noisy sensing, one factor at a time"). The band is the property es-robust relies on: a tube
// at nominal coverage, neither swallowing candidates nor letting real positions out.
TEST_P(TubeCoverage, MissesWithinAFactorTwoOfItsBudgetAndNotWhenTwiceOrHalfAsWide) {
  const Coverage c = measure(GetParam(), 2000, 1);
  print(GetParam(), c);
  ASSERT_GT(c.cases[0], 40000);
  const double miss = missRate(c, 0), wide = missRate(c, 1), narrow = missRate(c, 2);
  EXPECT_GE(miss, 0.5 * c.alpha) << GetParam() << ": the tube misses " << miss << " against alpha " << c.alpha;
  EXPECT_LE(miss, 2.0 * c.alpha) << GetParam() << ": the tube misses " << miss << " against alpha " << c.alpha;
  EXPECT_LT(wide, 0.5 * c.alpha) << GetParam() << ": twice as wide, it misses " << wide;
  EXPECT_GT(narrow, 2.0 * c.alpha) << GetParam() << ": half as wide, it misses " << narrow;
}

INSTANTIATE_TEST_SUITE_P(Presets, TubeCoverage,
                         ::testing::Values("adsb-good", "adsb-poor", "radar", "adsb-good-correlated"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace deconflict::robust

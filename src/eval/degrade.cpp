// Safety as the world gets harder (include/deconflict/eval/degrade.hpp): one sweep per level, reduced to rates.
#include <deconflict/eval/degrade.hpp>

#include <stdexcept>
#include <string>
#include <utility>

namespace deconflict::eval {

static_assert(kSummaryPercentiles[4] == 0.50, "the median's place in the summary's percentiles");

encounters::EncounterModel levelModel(const DegradeSpec& spec, std::size_t level) {
  encounters::EncounterModel m = spec.model;
  const DegradeLevel& l = spec.levels.at(level);
  m.sensing = l.sensing;
  m.wind = l.wind;
  m.limits = l.limits;
  m.validate();
  return m;
}

DegradeResult runDegrade(const DegradeSpec& spec, int threads,
                         const std::function<void(std::size_t, std::uint64_t, std::uint64_t)>& progress,
                         const std::atomic<bool>* stop, DegradeResult done) {
  if (spec.levels.empty()) throw std::invalid_argument("degrade: no level named");
  if (done.levels_done > spec.levels.size() || done.cells.size() != done.levels_done * spec.strategies.size())
    throw std::invalid_argument("degrade: the levels done (" + std::to_string(done.levels_done) + ", " +
                                std::to_string(done.cells.size()) + " cells) do not fit the spec");
  // Every level fits the model before anything is flown.
  for (std::size_t l = 0; l < spec.levels.size(); ++l) (void)levelModel(spec, l);
  DegradeResult result = std::move(done);
  for (std::size_t l = result.levels_done; l < spec.levels.size(); ++l) {
    SweepSpec sweep;
    sweep.model_file = spec.model_file;
    sweep.model = levelModel(spec, l);
    sweep.seed = spec.seed;
    sweep.encounters = spec.encounters;
    sweep.strategies = spec.strategies;
    sweep.strategy_params = spec.strategy_params;
    const SweepProgress report = progress ? SweepProgress([&](std::uint64_t done, std::uint64_t total) {
      progress(l, done, total);
    })
                                          : SweepProgress();
    const SweepSlice slice = runSweep(sweep, 0, spec.encounters, threads, {}, report, SweepControl{.stop = stop, .commit = {}});
    if (slice.done < spec.encounters) break;  // stopped: this level is dropped whole
    const SweepSummary summary = summarizeSweep(sweep, slice.records);
    for (std::size_t k = 0; k < spec.strategies.size(); ++k) {
      const StrategySummary& st = summary.per_strategy[k];
      DegradeCell cell;
      cell.level = l;
      cell.strategy = k;
      cell.encounters = st.encounters;
      cell.losses = st.loss_of_separation.count;
      cell.near_collisions = st.near_collision.count;
      cell.loss_wilson95 = st.loss_of_separation.wilson95;
      cell.d_min_over_r_safe_p50 = st.d_min_over_r_safe.empty ? 0.0 : st.d_min_over_r_safe.at[4];  // kSummaryPercentiles[4] = 0.50
      cell.versus_none = st.versus_none;
      result.cells.push_back(cell);
    }
    result.levels_done = l + 1;
  }
  return result;
}

}  // namespace deconflict::eval

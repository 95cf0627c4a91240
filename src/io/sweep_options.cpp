// `deconflict sweep`'s options opened as a sweep: a new one's spec, or an interrupted one's directory, with which the
// options given must agree.
#include <deconflict/io/sweep.hpp>

#include <deconflict/eval/sweep_summary.hpp>
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/output_dir.hpp>
#include <deconflict/io/scenario.hpp>
#include <deconflict/io/strategy_params.hpp>
#include <deconflict/io/world.hpp>

#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::io {

namespace {

// A resumed sweep flies with its directory's settings; an option given on the command line must agree with them.
void requireAgreement(const SweepOptions& o, const eval::SweepSpec& spec) {
  const auto disagree = [&](const std::string& option, const std::string& value, const std::string& recorded) {
    throw std::runtime_error("sweep --resume " + o.resume + ": " + option + " " + value + " disagrees with the sweep's " +
                             recorded + " (options may be left out: the directory has them)");
  };
  if (o.given_encounters && o.encounters != spec.encounters)
    disagree("--encounters", std::to_string(o.encounters), std::to_string(spec.encounters));
  if (o.given_seed && o.seed != spec.seed) disagree("--seed", std::to_string(o.seed), std::to_string(spec.seed));
  // A sweep flies `none` beside what it was asked for (eval::withReference); a directory of an older build may not.
  const std::vector<std::string> given = o.given_strategy ? nameList(o.strategy, "--strategy") : spec.strategies;
  if (given != spec.strategies && eval::withReference(given) != spec.strategies) {
    std::string recorded;
    for (const auto& s : spec.strategies) recorded += (recorded.empty() ? "" : ",") + s;
    disagree("--strategy", o.strategy, recorded);
  }
  if (o.given_model && encounterModelJson(loadEncounterModel(o.model)) != encounterModelJson(spec.model))
    disagree("--model", o.model, "model (" + o.resume + "/encounter_model.yaml)");
  if (!o.sensing.empty() && o.sensing != spec.sensing_override)
    disagree("--sensing", o.sensing,
             "sensing (" + (spec.sensing_override.empty() ? "the model's" : spec.sensing_override) + ")");
  if (o.given_equipage) {
    eval::SweepSpec given_spec;
    parseEquipage(o.equipage, given_spec, "--equipage");
    if (given_spec.equipage != spec.equipage || given_spec.with_own != spec.with_own)
      disagree("--equipage", o.equipage, "equipage (" + equipageText(spec) + ")");
  }
  if (!o.right_of_way.empty() && o.right_of_way != spec.right_of_way)
    disagree("--right-of-way", o.right_of_way, "right of way (" + (spec.right_of_way.empty() ? "none given" : spec.right_of_way) + ")");
  if (!o.strategy_params.empty()) {
    if (sweepStrategyParams(spec, o.strategy_params, "--strategy-param", "--right-of-way") != spec.strategy_params) {
      std::string given;
      for (const std::string& t : o.strategy_params) given += (given.empty() ? "" : " ") + t;
      disagree("--strategy-param", given,
               "strategy parameters (" + (spec.strategy_params.empty() ? "none given" : strategyParamsText(spec.strategy_params)) + ")");
    }
  }
  if (o.given_out && std::filesystem::weakly_canonical(o.out) != std::filesystem::weakly_canonical(o.resume))
    disagree("--out", o.out, "directory");
}

eval::SweepSpec specOf(const SweepOptions& o) {
  eval::SweepSpec spec;
  spec.model_file = encounterModelFileOrDefault(o.model);
  spec.model = loadEncounterModel(spec.model_file);
  if (!o.sensing.empty()) {
    spec.model.sensing = sensingPresetOrThrow(o.sensing);
    spec.model.validate();
    spec.sensing_override = o.sensing;
  }
  spec.seed = o.seed;
  spec.encounters = o.encounters;
  spec.strategies = eval::withReference(nameList(o.strategy, "--strategy"));
  parseEquipage(o.equipage, spec, "--equipage");
  spec.right_of_way = o.right_of_way;
  spec.strategy_params = sweepStrategyParams(spec, o.strategy_params, "--strategy-param", "--right-of-way");
  return spec;
}

}  // namespace

std::vector<std::string> nameList(const std::string& text, const std::string& option) {
  std::vector<std::string> names;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const auto first = item.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    names.push_back(item.substr(first, item.find_last_not_of(" \t") - first + 1));
  }
  checkNameList(names, option);
  return names;
}

void checkNameList(const std::vector<std::string>& names, const std::string& option) {
  if (names.empty()) throw std::invalid_argument(option + ": no name given");
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (names[i] == names[j]) throw std::invalid_argument(option + ": " + names[i] + " is named twice");
}

sim::StrategyParams sweepStrategyParams(const eval::SweepSpec& spec, std::span<const std::string> texts,
                                        const std::string& option, const std::string& right_of_way_option) {
  if (texts.empty()) return {};
  eval::SweepSpec without = spec;  // the right-of-way rule and the model's parameters, not those being read
  without.strategy_params.clear();
  const sim::StrategyParams params =
      readStrategyParamOptions(texts, option, eval::generateSweepEncounter(without, 0).scenario);
  refuseRightOfWayConflict(params, spec.right_of_way, option, right_of_way_option);
  return params;
}

OpenedSweep openSweep(const SweepOptions& options, bool write) {
  OpenedSweep sweep;
  if (!options.resume.empty()) {
    requireOutputsOf(options.resume, "deconflict sweep", "sweep --resume", "an interrupted sweep's directory");
    SweepCheckpoint checkpoint = SweepDirectory::read(options.resume);
    requireAgreement(options, checkpoint.spec);
    sweep.spec = std::move(checkpoint.spec);
    sweep.done = checkpoint.done;
    if (write) sweep.files = SweepDirectory::resume(options.resume);
  } else {
    sweep.spec = specOf(options);
    eval::checkSweepSpec(sweep.spec);  // a bad strategy name fails before the directory is touched
    if (write) {
      guardOutputDirectory(options.out, sweepIdentity(sweepSettingsJson(sweep.spec)), options.force);
      sweep.files = SweepDirectory::create(sweep.spec, options.out);
    }
  }
  return sweep;
}

}  // namespace deconflict::io

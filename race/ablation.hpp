#pragma once
// Ablation between two configurations of an irace log (docs/ablation.md), as irace 3.5's
// ablation() does it (Fawcett and Hoos 2016): from the source, each step makes one
// configuration per parameter still differing from the target (that parameter set to the
// target's value, with the parameters it activates taken from the target too), races them on
// the ablation's instance-seed pairs, and keeps the best; the path of best configurations from
// source to target shows which changes matter.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "race/evaluator.hpp"
#include "race/irace_log.hpp"
#include "race/parameters.hpp"
#include "race/race.hpp"
#include "race/sampler.hpp"
#include "race/scenario.hpp"

namespace automode::race {

struct AblationOptions {
  enum class Type { kFull, kRacing };
  int src = 1;                          // the source's ID in the log
  std::optional<int> target;            // the target's ID; unset: the last iteration's elite
  std::vector<std::string> parameters;  // the parameters to change; empty: all
  Type type = Type::kFull;
  int n_instances = 1;  // full: n_instances * firstTest instances (then whole blocks of them)
  std::uint64_t seed = 1234567;
};

// What the ablation starts from: the log's scenario, space, instances and configurations.
struct AblationInput {
  const Scenario* scenario = nullptr;
  const ParameterSpace* space = nullptr;
  const std::vector<std::string>* instances = nullptr;
  const std::vector<Candidate>* configurations = nullptr;  // allConfigurations
  const std::vector<int>* iteration_elites = nullptr;
};

struct AblationStep {
  std::vector<std::string> parameters;            // those still differing, at the step's start
  std::vector<Candidate> candidates;              // one per parameter that could change
  std::vector<std::vector<std::string>> changed;  // per candidate: its changed parameters
  std::size_t best = 0;                           // index in candidates
};

struct AblationResult {
  int source_id = 0, target_id = 0;  // in the log
  // Every configuration: ID 1 the source, then each step's, the target last (new IDs, as irace).
  std::vector<Candidate> configurations;
  std::vector<InstanceSeed> pairs;
  std::vector<std::vector<double>> costs;  // costs[pair][configuration ID - 1]; NaN: not run
  std::vector<AblationStep> steps;
  std::vector<int> trajectory;  // IDs: the source, each step's best, the target
  int best_id = 0;              // the best of the trajectory (irace's overall ranks)
  bool stopped_early = false;   // a step could change no parameter
};

// What the ablation reports as it goes (each optional).
struct AblationReport {
  std::function<void(const AblationResult&)> started;  // source, target, pairs known
  std::function<void(const AblationStep&)> generated;  // a step's candidates made
  std::function<void(const RaceStep&)> race_step;
  std::function<void(const AblationStep&, const Candidate& from)> chosen;
  // The ablation so far, after the source and target ran and after each step (as irace saves
  // its ablation log): the configurations up to the step's, their costs, the trajectory so
  // far, best_id the current best.
  std::function<void(const AblationResult&)> progressed;
};

// RaceError for an unknown source, target or parameter, source and target equal on every
// parameter asked for, or a capped scenario (not supported yet).
AblationResult run_ablation(const AblationInput& input, const AblationOptions& options,
                            Evaluator& evaluator, const AblationReport& report = {});

// The ablation log irace's ablation() saves (ablationLogFile, log-ablation.Rdata): the list
// `ablog` (changes, configurations, experiments, instances, scenario, trajectory, best,
// complete) that irace's plotAblation() reads. `seed` goes into its scenario (irace keeps the
// log's); `complete` false for
// the log of an ablation still running (AblationReport::progressed).
std::string ablation_log_file(const AblationResult& result, const AblationInput& input,
                              std::uint64_t seed, bool complete = true);

}  // namespace automode::race

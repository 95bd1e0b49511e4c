#pragma once
// irace's post-selection (scenario option postselection > 0; irace 3.5's psRace with
// elites = TRUE, docs/race.md "Post-selection"): after the tuning, one more non-elitist race
// among the elites of every iteration on fresh (instance, seed) pairs, with a budget of
// ceiling(postselection x maxExperiments) experiments, to a single survivor.
#include <cstdint>
#include <string>
#include <vector>

#include "race/evaluator.hpp"
#include "race/iterated_race.hpp"
#include "race/parameters.hpp"
#include "race/race.hpp"
#include "race/scenario.hpp"

namespace automode::race {

inline constexpr std::uint64_t kPostselectionSeed = 1234567;  // psRace's default seed

struct PostselectionResult {
  std::vector<int> candidates;  // every iteration's elites, duplicates dropped
  std::int64_t budget = 0;      // ceiling(postselection x maxExperiments)
  RaceOutcome outcome;          // outcome.alive.front() is the post-selected configuration
  std::vector<double> means;    // mean cost of each candidate in this race (NaN if not run)
};

// Runs the post-selection race. RaceError "postselection: ..." when there are fewer than two
// candidates (irace: "The number configurations should be > 1.").
PostselectionResult postselection_race(const Scenario& scenario, const ParameterSpace& space,
                                       const IteratedRaceResult& result,
                                       const std::vector<std::string>& instances,
                                       Evaluator& evaluator,
                                       const std::function<void(const RaceStep&)>& on_step = {});

// The configurations the post-selection races: every iteration's elites, in order, once each.
std::vector<int> postselection_candidates(const IteratedRaceResult& result);

// What irace prints (without its time stamps): the settings, then "# Elite configurations
// ..." and the post-selected configuration's table. irace prints its race table between the two
// (runner/irace_output.hpp) and, reading its log file, names it in the settings.
std::string postselection_header(const PostselectionResult& ps, const Scenario& scenario,
                                 const std::string& log_file = "");
std::string postselection_elites(const PostselectionResult& ps, const Scenario& scenario,
                                 const ParameterSpace& space, const IteratedRaceResult& result);
std::string postselection_report(const PostselectionResult& ps, const Scenario& scenario,
                                 const ParameterSpace& space, const IteratedRaceResult& result);

}  // namespace automode::race

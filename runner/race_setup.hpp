#pragma once
// `automode race` before the race starts: the scenario with its overrides, the parameter
// space, forbidden and initial configurations, instances, the journal to resume or to start,
// the seed, the timeouts (RaceSetup); then the evaluator the race calls (RaceEvaluators).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "race/evaluator.hpp"
#include "race/iterated_race.hpp"
#include "race/journal.hpp"
#include "race/parameters.hpp"
#include "race/scenario.hpp"
#include "runner/race_mpi.hpp"
#include "runner/race_options.hpp"

namespace automode::runner {

struct RaceSetup {
  race::Scenario scenario;            // overrides applied, validated
  race::IteratedRaceOptions options;  // mode, seed (drawn when the scenario has none), cap
  // "builtin" or "process": the evaluator of every rank when `mpi`.
  std::string evaluator_name;
  // MPI (docs/mpi.md): spread over the ranks of an mpirun job; rank 0 runs the race.
  bool mpi = false;
  int mpi_rank = 0, mpi_size = 1;
  race::ParameterSpace space;
  race::Forbidden forbidden;
  std::vector<race::Configuration> initial;  // the configurations file, forbidden rows dropped
  std::vector<std::string> instances;
  std::vector<std::string> test_instances;  // testInstancesDir / testInstancesFile, or none
  // --only-test: every row of its file (ID = row + 1) and the IDs to test (forbidden rows
  // dropped, with a warning each).
  std::vector<race::Configuration> only_test;
  std::vector<int> only_test_ids;
  std::optional<race::Journal> journal;     // the journal --resume read
  std::string journal_path;                 // --resume's or --journal's path; "" for none
  std::unique_ptr<race::JournalWriter> writer;
  // Beside the journal: every experiment as a CSV row (race::experiment_table_path).
  std::unique_ptr<race::ExperimentTable> table;
  double timeout = 0.0;     // seconds per target-runner call, 0 = none
  double heartbeat = 60.0;  // seconds between heartbeat lines, 0 = none
};

// Reads and checks everything the race needs, in the order a user fixes mistakes (command
// line, output paths, scenario, parameter files, journal); writes a new journal's header or
// checks the resumed one's. Without --scenario, ./scenario.txt is read when it exists (as
// irace does). Throws race::RaceError or automode::Error with a one-line message.
RaceSetup set_up_race(const RaceCommandOptions& given);

// The evaluator the race calls: the builtin or process evaluator, behind a JournalEvaluator
// when there is a journal. Both stop on StopSignals (runner/stop_signals.hpp).
struct RaceEvaluators {
  std::unique_ptr<race::Evaluator> local;  // under MPI: the evaluator behind the MPI one
  std::unique_ptr<race::Evaluator> evaluator;
  std::unique_ptr<race::JournalEvaluator> journaled;
  MpiStats mpi;  // under MPI, on rank 0
  race::Evaluator& used() { return journaled ? *journaled : *evaluator; }
};
RaceEvaluators make_race_evaluators(const RaceSetup& setup);

}  // namespace automode::runner

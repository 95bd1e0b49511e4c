#pragma once
// What `automode race` prints and writes: the plan, a progress line per race step and a line
// per iteration on stderr, the journal's summary, and at the end irace's two final sections
// on stdout and the --summary JSON (docs/race.md, "Output").
#include <exception>
#include <optional>
#include <string>

#include "race/iterated_race.hpp"
#include "race/journal.hpp"
#include "race/postselection.hpp"
#include "race/testing.hpp"
#include "runner/irace_output.hpp"
#include "runner/race_options.hpp"
#include "runner/race_setup.hpp"

namespace automode::runner {

class RaceReporter {
 public:
  // `journaled` is the journal evaluator of the run, or null without a journal.
  RaceReporter(const RaceCommandOptions& options, const RaceSetup& setup,
               race::JournalEvaluator* journaled);

  // The plan (and the target-runner settings, and what a resumed journal holds), up front.
  void plan() const;
  // One race step ended (with --verbose, also irace's race table row).
  void step(const race::RaceProgress& p);
  // An iteration ended: its line, and its journal record (or, resuming, the check of the
  // record the journal holds).
  void iteration(const race::IterationRecord& r);
  // After irace's time estimation (maxTime only): what it measured, the budget it leaves, and
  // irace's warning when the iterations had to be fewer.
  void estimation(const race::TimeEstimation& e) const;
  // The race was stopped by a signal: what is kept and how to resume. Returns the exit status.
  int interrupted(const std::exception& error) const;
  // The race ended: the journal counts, the stop reason, irace's final sections on stdout and
  // the elites' means on stderr. Throws race::RaceError when no configuration survived.
  void finish(const race::IteratedRaceResult& result) const;
  // The testing on the test instances (null when the scenario has none), printed as irace
  // prints it.
  void testing(const race::TestingResult* testing, const race::IteratedRaceResult& result) const;
  // With --irace-output (runner/irace_output.hpp): irace's loop state, and a race's end with
  // the result after its iteration.
  void loop(const race::LoopState& state);
  void race_end(const race::IteratedRaceResult& so_far) const;
  // The post-selection race starts (with --irace-output, irace's settings and table header),
  // a step of it (stderr), and its report (stdout).
  void postselection_start(const race::IteratedRaceResult& result, std::int64_t budget);
  void postselection_step(const race::RaceStep& step, std::int64_t budget) const;
  void postselection(const race::PostselectionResult& ps,
                     const race::IteratedRaceResult& result) const;
  // The --summary file, when asked for (with the post-selection and the testing, when run,
  // and under MPI the experiments each rank evaluated).
  void write_summary(const race::IteratedRaceResult& result,
                     const race::PostselectionResult* postselection,
                     const race::TestingResult* testing,
                     const std::vector<std::uint64_t>* mpi_per_rank = nullptr) const;

 private:
  const RaceCommandOptions& options_;
  const RaceSetup& setup_;
  race::JournalEvaluator* journaled_;
  race::RacePlan plan_;
  std::optional<IraceOutput> irace_;  // with --irace-output
  int current_iteration_ = 1;
  std::size_t iterations_confirmed_ = 0;
};

}  // namespace automode::runner

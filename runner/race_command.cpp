#include "runner/race_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>

#include "race/error.hpp"
#include "race/irace_log.hpp"
#include "race/iterated_race.hpp"
#include "race/postselection.hpp"
#include "race/process_evaluator.hpp"
#include "race/random.hpp"
#include "race/sampler.hpp"
#include "race/testing.hpp"
#include "runner/cli_support.hpp"
#include "runner/log.hpp"
#include "runner/numbers.hpp"
#include "runner/race_init.hpp"
#include "runner/race_mpi.hpp"
#include "runner/race_options.hpp"
#include "runner/race_report.hpp"
#include "runner/race_setup.hpp"
#include "runner/stop_signals.hpp"

namespace automode::runner {
namespace {

// irace's --check (its checkTargetFiles): two configurations sampled uniformly, IDs
// "testConfig1" and "testConfig2", then those of configurationsFile (IDs 1, 2, ...), each run
// once on the first instance (a random one with sampleInstances) with seed 1234567.
int run_check(const RaceSetup& setup, race::Evaluator& evaluator) {
  race::Random rng(setup.options.seed);
  std::vector<race::Configuration> configurations;
  std::vector<race::Experiment> batch;
  for (int k = 0; k < 2; ++k)
    configurations.push_back(race::sample_uniform(setup.space, setup.forbidden, rng));
  configurations.insert(configurations.end(), setup.initial.begin(), setup.initial.end());
  const std::size_t instance =
      setup.scenario.sample_instances
          ? rng.uniform_int(static_cast<std::uint32_t>(setup.instances.size()))
          : 0;
  for (std::size_t k = 0; k < configurations.size(); ++k) {
    race::Experiment e;
    e.configuration_id = static_cast<int>(k < 2 ? k + 1 : k - 1);
    if (k < 2) e.configuration_label = fmt::format("testConfig{}", k + 1);
    e.instance_index = static_cast<int>(instance) + 1;
    e.instance = setup.instances[instance];
    e.seed = 1234567;
    e.configuration = &configurations[k];
    e.command_line = setup.space.command_line(configurations[k]);
    batch.push_back(std::move(e));
  }
  std::vector<race::Result> results;
  try {
    results = evaluator.evaluate(batch);
  } catch (const std::exception& error) {  // RaceError, or automode::Error from the simulator
    if (StopSignals::stop_flag().load()) throw;  // interrupted: cmd_race says so
    throw race::RaceError(fmt::format("race: --check: check unsuccessful: {}", error.what()));
  }
  const std::string checking = fmt::format(
      "# Checking scenario {}: {} parameters, {} instance{}; executing the "
      "{} evaluator ({} times) on instance {} ({}), seed 1234567\n",
      setup.scenario.scenario_file, setup.space.size(), setup.instances.size(),
      setup.instances.size() == 1 ? "" : "s", setup.evaluator_name, batch.size(), instance + 1,
      race::escape_control_characters(setup.instances[instance]));
  // All on stdout once the runs succeeded, as irace prints its check (stderr stays for errors).
  std::string out = checking + "# ID  cost  time  command line\n";
  for (std::size_t k = 0; k < batch.size(); ++k) {
    const race::Experiment& e = batch[k];
    out += fmt::format("{}  {}  {}  {}\n", race::id_of(e), format_number(results[k].cost),
                       results[k].time ? format_number(*results[k].time) : std::string("NA"),
                       e.command_line);
  }
  out += "# Check successful.\n";
  std::fputs(out.c_str(), stdout);
  return 0;
}

// The seed of the test instances' seeds: derived from the race's, so a run repeats them (R's
// random stream, which irace draws them from, cannot be reproduced; docs/race.md, "Testing").
std::uint64_t testing_seed(std::uint64_t race_seed) { return race_seed ^ 0x74657374ULL; }

// irace's --only-test (its testing_fromfile): the file's configurations, IDs 1, 2, ... in file
// order, each run once on every test instance; the report on stdout.
int run_only_test(const RaceSetup& setup, race::Evaluator& evaluator) {
  if (!setup.scenario.seed)
    log_info(fmt::format("# --only-test: seed {} drawn at random (--seed {} repeats these tests)",
                         setup.options.seed, setup.options.seed));
  race::IteratedRaceResult rows;
  for (std::size_t k = 0; k < setup.only_test.size(); ++k)
    rows.configurations.push_back({static_cast<int>(k) + 1, 0, setup.only_test[k]});
  const race::TestingResult testing = race::test_configurations(
      rows, setup.space, setup.test_instances, setup.only_test_ids, evaluator,
      testing_seed(setup.options.seed), race::capping_settings(setup.scenario));
  std::fputs(race::only_test_report(testing, setup.space, rows, setup.scenario.quiet).c_str(),
             stdout);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int cmd_race(const std::vector<std::string>& args) {
  const std::optional<RaceCommandOptions> options = parse_race_options(args);
  if (!options) return 0;  // --help or --version
  if (options->init) return init_race_folder(".");
  // Under MPI (docs/mpi.md) every rank sets up the same race; rank 0 runs it, the others
  // evaluate what it sends them. A worker whose set-up fails answers rank 0 with its error.
  std::optional<RaceSetup> set_up;
  StopSignals stop_signals;
  RaceEvaluators evaluators;
  try {
    set_up.emplace(set_up_race(*options));
    evaluators = make_race_evaluators(*set_up);
  } catch (const std::exception& error) {
    if (mpi_started() && mpi_rank() > 0)
      return serve_mpi(nullptr, error.what());  // rank 0 adds "(on MPI rank K)"
    if (!mpi_started()) throw;
    return fail_mpi_setup(error, evaluators.mpi);  // rank 0: the workers stop and stay quiet
  }
  const RaceSetup& setup = *set_up;
  if (setup.mpi && setup.mpi_rank > 0) return serve_mpi(evaluators.evaluator.get(), "");
  // Rank 0: the workers stop when the run ends, however it ends.
  const MpiJobEnd mpi_end(evaluators.mpi, setup.mpi);
  if (options->check || options->only_test_given) {
    const char* what = options->check ? "--check" : "--only-test";
    try {
      return options->check ? run_check(setup, evaluators.used())
                            : run_only_test(setup, evaluators.used());
    } catch (const std::exception& error) {
      if (!StopSignals::stop_flag().load()) throw;
      const int signal = StopSignals::received();
      log_error(fmt::format("automode race: {} received: {}; {} runs no race: nothing to resume",
                            StopSignals::name(signal), error.what(), what));
      return StopSignals::exit_status(signal);
    }
  }
  RaceReporter reporter(*options, setup, evaluators.journaled.get());
  reporter.plan();
  race::IteratedRaceResult result;
  std::optional<race::PostselectionResult> postselection;
  std::optional<race::TestingResult> testing;
  const auto started = std::chrono::steady_clock::now();
  // irace's log (docs/race.md, "The irace log"), for irace's own R functions: rewritten after
  // every iteration, as irace does, and at the end.
  const auto write_log = [&](const race::IteratedRaceResult& so_far) {
    if (setup.scenario.log_file.empty()) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    race::IraceLogInput log{&setup.scenario,    &setup.space, &setup.instances,
                            setup.options.seed, &so_far,      elapsed};
    write_file_atomically(setup.scenario.log_file, race::irace_log_file(log));
  };
  try {
    result = race::iterated_race(
        setup.scenario, setup.space, setup.forbidden, setup.initial, setup.instances,
        evaluators.used(), setup.options, [&](const race::RaceProgress& p) { reporter.step(p); },
        [&](const race::IterationRecord& r) { reporter.iteration(r); },
        [&](const race::TimeEstimation& e) { reporter.estimation(e); },
        [&](const race::IteratedRaceResult& so_far) {
          reporter.race_end(so_far);
          write_log(so_far);
        },
        [&](const race::LoopState& state) { reporter.loop(state); });
    reporter.finish(result);
    if (setup.scenario.postselection > 0) {
      // Not journaled, like the testing; extra experiments beyond maxExperiments, as in irace.
      const std::int64_t budget = static_cast<std::int64_t>(std::ceil(
          setup.scenario.postselection * static_cast<double>(setup.scenario.max_experiments)));
      reporter.postselection_start(result, budget);
      postselection = race::postselection_race(
          setup.scenario, setup.space, result, setup.instances, *evaluators.evaluator,
          [&](const race::RaceStep& step) { reporter.postselection_step(step, budget); });
      reporter.postselection(*postselection, result);
    }
    if (!setup.test_instances.empty()) {
      // Not journaled: a resumed run replays the race from its journal and tests again.
      const std::vector<int> ids = race::configurations_to_test(
          result, setup.scenario.test_nb_elites, setup.scenario.test_iteration_elites);
      testing = race::test_configurations(result, setup.space, setup.test_instances, ids,
                                          *evaluators.evaluator, testing_seed(setup.options.seed),
                                          race::capping_settings(setup.scenario));
      reporter.testing(&*testing, result);
    } else {
      reporter.testing(nullptr, result);
    }
  } catch (const std::exception& error) {
    if (!StopSignals::stop_flag().load()) throw;
    return reporter.interrupted(error);
  }
  std::vector<std::uint64_t> per_rank;
  if (setup.mpi) {
    per_rank = evaluators.mpi.per_rank();
    std::string counts;
    for (std::uint64_t n : per_rank) counts += fmt::format(" {}", n);
    log_info(fmt::format("# MPI: {} ranks; experiments evaluated by rank 0, 1, ...:{}",
                         per_rank.size(), counts));
  }
  reporter.write_summary(result, postselection ? &*postselection : nullptr,
                         testing ? &*testing : nullptr, setup.mpi ? &per_rank : nullptr);
  write_log(result);
  return 0;
}

}  // namespace automode::runner

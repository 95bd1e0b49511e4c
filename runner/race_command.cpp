#include "runner/race_command.hpp"

#include <exception>
#include <optional>

#include "race/iterated_race.hpp"
#include "runner/race_options.hpp"
#include "runner/race_report.hpp"
#include "runner/race_setup.hpp"
#include "runner/stop_signals.hpp"

namespace automode::runner {

int cmd_race(const std::vector<std::string>& args) {
  const std::optional<RaceCommandOptions> options = parse_race_options(args);
  if (!options) return 0;  // --help or --version
  const RaceSetup setup = set_up_race(*options);
  StopSignals stop_signals;
  RaceEvaluators evaluators = make_race_evaluators(setup);
  RaceReporter reporter(*options, setup, evaluators.journaled.get());
  reporter.plan();
  race::IteratedRaceResult result;
  try {
    result = race::iterated_race(
        setup.scenario, setup.space, setup.forbidden, setup.initial, setup.instances,
        evaluators.used(), setup.options, [&](const race::RaceProgress& p) { reporter.step(p); },
        [&](const race::IterationRecord& r) { reporter.iteration(r); });
  } catch (const std::exception& error) {
    if (!StopSignals::stop_flag().load()) throw;
    return reporter.interrupted(error);
  }
  reporter.finish(result);
  return 0;
}

}  // namespace automode::runner

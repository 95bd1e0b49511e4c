#include "runner/race_options.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <map>

#include "base/numbers.hpp"
#include "race/error.hpp"
#include "race/process_evaluator.hpp"
#include "race/scenario.hpp"
#include "runner/cli_support.hpp"
#include "runner/log.hpp"
#include "runner/version.hpp"

namespace automode::runner {
namespace {

constexpr const char* kDescription =
    "Tunes the parameters of an irace 3.5 scenario with irace's iterated race, or with\n"
    "AutoMoDe-Vanilla's F-Race (one race of B/6 uniformly sampled candidates).\n"
    "Prints the plan, a progress line per race step (with the ETA) and a line per iteration\n"
    "on stderr, and irace's final \"# Best configurations\" table and \"# Best configurations\n"
    "as commandlines\" on stdout.";

constexpr const char* kFooter =
    "Ctrl-C, SIGTERM and SIGHUP stop the race cleanly (exit status 128 + the signal: 130,\n"
    "143, 129): running target-runners are killed with their process groups, finished\n"
    "experiments stay in the journal and the command to resume is printed. A second signal\n"
    "of the same kind kills at once. A cost of Inf or -Inf (also 1e309) rejects the\n"
    "configuration at once, as in irace: a warning names it, and it is never sampled again.\n"
    "docs/target-runners.md has the details.\n"
    "\n"
    "irace options override the scenario file (--opt value or --opt=value); docs/race.md lists\n"
    "them with what automode does with each.\n"
    "\n"
    "Numbers: the files, irace options and target-runner output follow R's grammar,\n"
    "--timeout and --heartbeat automode's strict decimal one: docs/numbers.md\n";

}  // namespace

std::optional<RaceCommandOptions> parse_race_options(const std::vector<std::string>& args) {
  RaceCommandOptions o;
  o.args = args;
  CLI::App app(kDescription, "automode race");
  app.footer(kFooter);
  app.allow_extras();
  // A flag given twice takes its last value (a resume may repeat the run's arguments and
  // add --evaluator again).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.set_help_flag("-h,--help", "print this help and exit");
  bool version = false;
  std::string timeout_text, heartbeat_text, log_level_text;
  app.add_option("-s,--scenario", o.scenario,
                 "irace scenario file (default, as irace: ./scenario.txt)")
      ->type_name("FILE")
      ->check(path_value());
  app.add_option("--mode", o.mode,
                 "the algorithm (default: the scenario's .automode_mode, else irace)")
      ->type_name("irace|frace");
  app.add_option("--evaluator", o.evaluator,
                 "automode's PFSMs simulated in-process, or the scenario's targetRunner; mpi: "
                 "spread over the ranks of `mpirun -np N` (docs/mpi.md), each simulating, or "
                 "with mpi-process each calling the targetRunner (default: "
                 ".automode_evaluator, else process)")
      ->type_name("builtin|process|mpi|mpi-process");
  app.add_flag("--mpi-target-runner", o.mpi_target_runner,
               "with --evaluator mpi: the ranks call the scenario's targetRunner (as "
               "mpi-process) instead of simulating");
  app.add_flag("--no-cap", o.no_cap, "lift irace's cap of 1024 configurations per iteration");
  app.add_flag("--verbose", o.verbose, "print irace's race table (one row per step) on stderr");
  app.add_flag("--irace-output", o.irace_output,
               "lay out stdout as R irace 3.5 does (its banner aside): iteration blocks, race "
               "tables, elites, the stop reason");
  app.add_option("--log-level", log_level_text,
                 "what stderr shows: error, warn, info (the default: plans, progress), debug "
                 "(one line per experiment) or trace (and each target-runner command); "
                 "above the scenario's debugLevel and AUTOMODE_LOG_LEVEL")
      ->type_name("LEVEL");
  app.add_option("--summary", o.summary,
                 "write a JSON summary (elites, mean costs, stop reason, budget)")
      ->type_name("FILE.json")
      ->check(path_value());
  app.add_option("--journal", o.journal,
                 "record every finished experiment (and each iteration as it ends) in a new "
                 "journal, so an interrupted run can be resumed")
      ->type_name("FILE.jsonl")
      ->check(path_value());
  app.add_option("--resume", o.resume,
                 "continue the run of that journal: give the same --scenario and overrides "
                 "(--parallel and --evaluator may change); experiments in the journal are not "
                 "run again, new ones are appended")
      ->type_name("FILE.jsonl")
      ->check(path_value());
  app.add_option("--timeout", timeout_text,
                 "process evaluator: kill a target-runner call (its process group) "
                 "after this long, then retry it targetRunnerRetries times (default: the "
                 "scenario's .automode_timeout, else none)")
      ->type_name("SECONDS");
  app.add_option("--heartbeat", heartbeat_text,
                 "process evaluator: at most one line this often naming the calls "
                 "running longer than this and 10x the median call (default: "
                 ".automode_heartbeat, else 60; 0 = none)")
      ->type_name("SECONDS");
  app.add_flag("-v,--version", version, "print automode's version and exit (as irace -v)");
  app.add_option("--only-test", o.only_test,
                 "as irace --only-test: run the configurations of FILE (configurationsFile's "
                 "format) once on every test instance and print irace's testing report; no race")
      ->type_name("FILE")
      ->check(path_value());
  app.add_flag("-i,--init", o.init,
               "as irace --init: write a scenario ready to run into this folder (Vanilla's "
               "F-Race on the aggregation mission: scenario.txt, parameters.txt, instances.txt, "
               "aggregation.toml, target-runner), keeping files already there; then exit");
  app.add_flag("-c,--check", o.check,
               "as irace --check: read and check the scenario and its files, run the "
               "target-runner (or the builtin evaluator) once for two uniformly sampled "
               "configurations and those of configurationsFile, then exit; no race");

  // irace's scenario flags: each value is kept as typed, for race::apply_overrides.
  const std::vector<race::ScenarioFlag> table = race::scenario_flag_table();
  std::vector<std::vector<std::string>> values(table.size());
  for (std::size_t k = 0; k < table.size(); ++k) {
    const race::ScenarioFlag& f = table[k];
    const std::string names = f.short_flag.empty() ? f.flag : f.short_flag + "," + f.flag;
    app.add_option(names, values[k], "scenario option " + f.name)
        ->group("irace options")
        ->type_name("VALUE")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    throw race::RaceError(fmt::format("race: {}", e.what()));
  }
  if (version) {
    std::fputs(version_line().c_str(), stdout);
    return std::nullopt;
  }
  if (const std::vector<std::string> rest = app.remaining(); !rest.empty()) {
    const std::string& a = rest.front();
    if (a.starts_with("-"))
      throw race::RaceError(
          fmt::format("race: unknown option {} (neither automode's nor an irace 3.5 scenario flag: "
                      "automode race --help lists them)",
                      race::escape_control_characters(a.substr(0, a.find('=')))));
    throw race::RaceError(
        fmt::format("race: unexpected argument {} (options only; the scenario is --scenario FILE)",
                    base::quoted(a)));
  }
  o.summary_given = app.count("--summary") > 0;
  o.only_test_given = app.count("--only-test") > 0;
  if (o.init && args.size() > 1)
    throw race::RaceError(
        "race: --init takes no other option (it writes a scenario into the current folder)");
  o.journal_given = app.count("--journal") > 0;
  o.resume_given = app.count("--resume") > 0;
  // automode's own flags: our grammar (docs/numbers.md), seconds in [0, 1e9].
  auto seconds = [&](const char* flag, const std::string& text, std::optional<double>& out) {
    if (app.count(flag) == 0) return;
    const auto s =
        base::parse_real(text, base::Grammar::kOurs, 0.0, 1e9, std::string("race: ") + flag);
    if (!s) throw race::RaceError(s.error);
    out = s.value;
  };
  seconds("--timeout", timeout_text, o.timeout);
  if (app.count("--log-level") > 0) {
    if (log_level_text.empty()) throw race::RaceError("race: --log-level: empty level");
    o.log_level = parse_log_level(log_level_text, "race: --log-level");  // set by set_up_race
  }
  seconds("--heartbeat", heartbeat_text, o.heartbeat);
  for (std::size_t k = 0; k < table.size(); ++k)
    for (const std::string& v : values[k]) {
      o.overrides.push_back(table[k].flag);
      o.overrides.push_back(v);
    }
  return o;
}

}  // namespace automode::runner

#include "runner/race_setup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "base/files.hpp"
#include "race/error.hpp"
#include "race/process_evaluator.hpp"
#include "runner/builtin_evaluator.hpp"
#include "runner/cli_support.hpp"
#include "runner/log.hpp"
#include "runner/numbers.hpp"
#include "runner/race_mpi.hpp"
#include "runner/stop_signals.hpp"

namespace automode::runner {
namespace {

std::string extra(const race::Scenario& s, const std::string& name) {
  auto it = s.extras.find(name);
  return it == s.extras.end() ? std::string() : it->second;
}

// A fingerprint of what shapes the race besides the header's own fields: the instances and
// the race settings (not --parallel, not the evaluator: they do not change results).
std::string setup_fingerprint(const race::Scenario& s, const std::vector<std::string>& instances,
                              const std::vector<race::Configuration>& initial,
                              const race::ParameterSpace& space, bool no_cap) {
  std::string text;
  for (const auto& i : instances) text += "instance " + i + "\n";
  for (const auto& c : initial) text += "initial " + space.command_line(c) + "\n";
  text += fmt::format(
      "first_test {} each_test {} confidence {} test_type '{}' elitist {} elitist_limit {} "
      "elitist_new_instances {} min_nb_survival {} nb_iterations {} nb_configurations {} "
      "nb_experiments_per_iteration {} mu {} soft_restart {} digits {} sample_instances {} "
      "deterministic {} no_cap {}\n",
      s.first_test, s.each_test, s.confidence, s.test_type, s.elitist, s.elitist_limit,
      s.elitist_new_instances, s.min_nb_survival, s.nb_iterations, s.nb_configurations,
      s.nb_experiments_per_iteration, s.mu, s.soft_restart, s.digits, s.sample_instances,
      s.deterministic, no_cap);
  if (!s.forbidden_file.empty()) {
    text += "forbidden " + race::read_text_file(s.forbidden_file, "forbidden file");
  }
  return race::content_hash(text);
}

// The files the race writes, checked before it starts (docs/journals.md, docs/outputs.md; an
// empty path, which would run silently without a journal or summary, is refused by the
// options' path_value check): a new journal only where nothing is yet and never on a directory
// or special file, a summary where it can be written.
void check_output_paths(const RaceCommandOptions& o) {
  if (!o.journal.empty() && o.resume.empty()) {
    const base::FileKind kind = base::file_kind(o.journal);
    if (kind == base::FileKind::kRegular)
      throw race::RaceError(
          fmt::format("race: journal {} exists (continue it with --resume {}, or remove it)",
                      o.journal, o.journal));
    if (kind != base::FileKind::kMissing)
      throw race::RaceError(fmt::format("race: --journal {}: is {}, not a journal file", o.journal,
                                        base::file_kind_name(kind)));
  }
  if (!o.summary.empty())
    if (const std::string problem = base::check_writable(o.summary); !problem.empty())
      throw race::RaceError(fmt::format("race: --summary {}: {}", o.summary, problem));
}

race::Mode mode_of(const RaceCommandOptions& o, const race::Scenario& scenario) {
  const std::string name = !o.mode.empty() ? o.mode : extra(scenario, ".automode_mode");
  if (name.empty() || name == "irace") return race::Mode::kIrace;
  if (name == "frace") return race::Mode::kFRace;
  throw race::RaceError(fmt::format("race: mode \"{}\" is not irace or frace", name));
}

std::string evaluator_of(const RaceCommandOptions& o, const race::Scenario& scenario) {
  std::string name = !o.evaluator.empty() ? o.evaluator : extra(scenario, ".automode_evaluator");
  if (name.empty()) name = "process";
  if (name != "builtin" && name != "process" && name != "mpi" && name != "mpi-process")
    throw race::RaceError(
        fmt::format("race: evaluator \"{}\" is not builtin, process, mpi or mpi-process", name));
  return name;
}

// The configurations file's rows, without the forbidden ones (a warning names each).
std::vector<race::Configuration> initial_configurations(const race::Scenario& scenario,
                                                        const race::ParameterSpace& space,
                                                        const race::Forbidden& forbidden) {
  std::vector<race::Configuration> initial;
  if (scenario.configurations_file.empty()) return initial;
  const race::ConfigurationsFile file =
      race::read_configurations(scenario.configurations_file, space, forbidden);
  for (std::size_t k = 0; k < file.configurations.size(); ++k) {
    if (std::find(file.forbidden.begin(), file.forbidden.end(), k) != file.forbidden.end()) {
      log_warn(fmt::format("automode race: warning: {}:{}: forbidden configuration dropped",
                           scenario.configurations_file, file.lines[k]));
      continue;
    }
    initial.push_back(file.configurations[k]);
  }
  return initial;
}

}  // namespace

RaceSetup set_up_race(const RaceCommandOptions& given) {
  // As irace: without --scenario, ./scenario.txt when there is one.
  RaceCommandOptions o = given;
  if (o.scenario.empty() && base::file_kind("scenario.txt") == base::FileKind::kRegular)
    o.scenario = "./scenario.txt";
  if (o.scenario.empty())
    throw race::RaceError(o.resume.empty()
                              ? "race: missing --scenario FILE (and no ./scenario.txt here)"
                              : "race: --resume needs the run's --scenario FILE (and overrides)");
  if (o.check && (o.journal_given || o.resume_given || o.summary_given))
    throw race::RaceError(
        "race: --check runs no race: give it without --journal, --resume and --summary");
  if (o.only_test_given && o.check)
    throw race::RaceError("race: give --check or --only-test, not both");
  if (o.irace_output && (o.check || o.only_test_given))
    throw race::RaceError(fmt::format(
        "race: --irace-output lays out a race's output, and {} runs no race: give it without "
        "--irace-output",
        o.check ? "--check" : "--only-test"));
  if (o.only_test_given && (o.journal_given || o.resume_given || o.summary_given))
    throw race::RaceError(
        "race: --only-test runs no race: give it without --journal, --resume and --summary");
  if (!o.journal.empty() && !o.resume.empty() && o.journal != o.resume)
    throw race::RaceError("race: --resume appends to its journal; do not give --journal too");
  check_output_paths(o);
  RaceSetup s;
  s.scenario = race::read_scenario(o.scenario);
  race::apply_overrides(s.scenario, o.overrides);
  s.scenario.validate();
  race::check_race_support(s.scenario);
  // No output over another or over an input: a summary over the journal would leave nothing to
  // resume, one over the scenario nothing to rerun (docs/outputs.md, "One file, one role").
  const std::string& journal = o.resume.empty() ? o.journal : o.resume;
  if (const std::string clash =
          same_file_clash({{o.resume.empty() ? "--journal" : "--resume", journal},
                           {"--summary", o.summary},
                           {"logFile (--log-file)", s.scenario.log_file}},
                          {{"--scenario", o.scenario},
                           {"parameterFile", s.scenario.parameter_file},
                           {"configurationsFile", s.scenario.configurations_file},
                           {"forbiddenFile", s.scenario.forbidden_file},
                           {"trainInstancesFile", s.scenario.train_instances_file},
                           {"testInstancesFile", s.scenario.test_instances_file},
                           {"targetRunner", s.scenario.target_runner},
                           {"targetEvaluator", s.scenario.target_evaluator}});
      !clash.empty())
    throw race::RaceError("race: " + clash);
  // irace's log is written at the end: its path is checked now, before any experiment.
  if (!s.scenario.log_file.empty())
    if (const std::string problem = base::check_writable(s.scenario.log_file); !problem.empty())
      throw race::RaceError(
          fmt::format("race: logFile (--log-file) {}: {}", s.scenario.log_file, problem));
  // The level of stderr: --log-level, else irace's debugLevel (1: debug, 2 and above: trace)
  // when it asks for more than the level already set (AUTOMODE_LOG_LEVEL, default info), else
  // warn with irace's quiet.
  if (o.log_level)
    set_log_level(*o.log_level);
  else if (s.scenario.debug_level > 0) {
    const auto wanted = s.scenario.debug_level == 1 ? spdlog::level::debug : spdlog::level::trace;
    if (wanted < log_level()) set_log_level(wanted);
  } else if (s.scenario.quiet && log_level() < spdlog::level::warn) {
    set_log_level(spdlog::level::warn);  // irace's quiet: warnings and errors only
  }
  s.options.mode = mode_of(o, s.scenario);
  s.options.lift_cap = o.no_cap;
  s.evaluator_name = evaluator_of(o, s.scenario);
  // MPI (docs/mpi.md): --evaluator mpi or mpi-process, or irace's mpi = 1 (whose workers run
  // the evaluator the scenario or --evaluator names, the process evaluator by default).
  if (s.evaluator_name == "mpi" || s.evaluator_name == "mpi-process" || s.scenario.mpi) {
    const std::string why =
        s.scenario.mpi && s.evaluator_name != "mpi" && s.evaluator_name != "mpi-process"
            ? "mpi = 1"
            : "--evaluator " + s.evaluator_name;
    if (s.evaluator_name == "mpi")
      s.evaluator_name = o.mpi_target_runner ? "process" : "builtin";
    else if (s.evaluator_name == "mpi-process" || o.mpi_target_runner)
      s.evaluator_name = "process";
    if (!s.scenario.target_evaluator.empty())
      throw race::RaceError(fmt::format(
          "race: {}: a targetEvaluator scores a whole race step at once, which MPI would split "
          "over ranks: run it with --parallel N (threads), or remove targetEvaluator",
          why));
    start_mpi("race: " + why, "race");
    s.mpi = true;
    s.mpi_rank = mpi_rank();
    s.mpi_size = mpi_size();
  } else if (o.mpi_target_runner) {
    throw race::RaceError(
        "race: --mpi-target-runner has the MPI workers run the target-runner: give it with "
        "--evaluator mpi");
  }
  if (!s.scenario.target_evaluator.empty()) {
    if (s.evaluator_name == "builtin")
      throw race::RaceError(
          "race: targetEvaluator is set, but the builtin evaluator runs no programs: give "
          "--evaluator process (or remove targetEvaluator)");
  }
  if (s.scenario.capping) {
    if (s.evaluator_name == "builtin")
      throw race::RaceError(
          "race: capping = 1 bounds a target-runner's time, but the builtin evaluator runs "
          "simulations of a fixed length: give --evaluator process (or set capping = 0)");
    if (!s.scenario.target_evaluator.empty())
      throw race::RaceError(
          "race: capping with a targetEvaluator is not supported: remove one of the two");
  }
  if (s.evaluator_name == "builtin" &&
      (s.scenario.aclib || !s.scenario.target_runner_launcher.empty()))
    log_warn(
        "automode race: warning: targetRunnerLauncher and aclib change how the target-runner "
        "is called; the builtin evaluator calls none (--evaluator process does)");
  // So do --timeout and --heartbeat, given on the command line (the scenario's variables may
  // serve another evaluator of the same file).
  if (s.evaluator_name == "builtin" && (o.timeout || o.heartbeat))
    log_warn(fmt::format(
        "automode race: warning: {} watches target-runner calls; the builtin evaluator makes "
        "none (--evaluator process does)",
        o.timeout ? "--timeout" : "--heartbeat"));

  s.space = race::read_parameters(s.scenario.parameter_file, s.scenario.digits);
  if (!s.scenario.forbidden_file.empty())
    s.forbidden = race::read_forbidden(s.scenario.forbidden_file, s.space);
  // --only-test tests its own file: the scenario's configurationsFile is not read (as irace).
  if (!o.only_test_given) s.initial = initial_configurations(s.scenario, s.space, s.forbidden);
  s.instances = race::train_instances(s.scenario);
  s.test_instances = race::test_instances(s.scenario);
  if (o.only_test_given) {
    if (s.test_instances.empty())
      throw race::RaceError(fmt::format(
          "race: --only-test {}: the scenario has no test instances (set testInstancesDir or "
          "testInstancesFile)",
          o.only_test));
    const race::ConfigurationsFile file =
        race::read_configurations(o.only_test, s.space, s.forbidden);
    s.only_test = file.configurations;
    for (std::size_t k = 0; k < file.configurations.size(); ++k) {
      if (std::find(file.forbidden.begin(), file.forbidden.end(), k) != file.forbidden.end()) {
        log_warn(fmt::format("automode race: warning: {}:{}: forbidden configuration dropped",
                             o.only_test, file.lines[k]));
        continue;
      }
      s.only_test_ids.push_back(static_cast<int>(k) + 1);
    }
    if (s.only_test_ids.empty())
      throw race::RaceError(
          fmt::format("race: --only-test {}: no configuration to test", o.only_test));
  }

  // The timeout and the heartbeat: the command line, else the scenario's variables (read
  // before any file is written, so a bad value leaves nothing behind).
  s.timeout =
      o.timeout ? *o.timeout : race::extra_seconds(s.scenario, ".automode_timeout").value_or(0.0);
  s.heartbeat = o.heartbeat ? *o.heartbeat
                            : race::extra_seconds(s.scenario, ".automode_heartbeat").value_or(60.0);
  // An MPI worker evaluates what rank 0 sends: it reads no journal and writes nothing.
  if (s.mpi && s.mpi_rank > 0) return s;

  // Resuming: read the journal first (a seed drawn at random is taken from its header).
  if (!o.resume.empty()) {
    s.journal = race::read_journal(o.resume);
    if (!s.journal->checksums)
      log_warn(
          fmt::format("automode race: warning: {} has no checksums (written before "
                      "automode checked its lines): resuming without checking them",
                      o.resume));
    if (!s.scenario.seed && s.journal->header && s.journal->header->seed)
      s.scenario.seed = s.journal->header->seed;
    race::check_journal_iterations(*s.journal, o.resume);
  }
  s.options.seed = s.scenario.seed
                       ? static_cast<std::uint64_t>(*s.scenario.seed)
                       : static_cast<std::uint64_t>(std::random_device{}() & 0x7fffffff);

  s.journal_path = !o.resume.empty() ? o.resume : o.journal;
  if (!s.journal_path.empty()) {
    // The seed goes in the header even when drawn, so a resume replays the same race.
    race::Scenario seeded = s.scenario;
    seeded.seed = static_cast<std::int64_t>(s.options.seed);
    race::JournalHeader header =
        race::journal_header(seeded, s.options.mode == race::Mode::kFRace ? "frace" : "irace");
    header.setup = setup_fingerprint(s.scenario, s.instances, s.initial, s.space, o.no_cap);
    // The table is checked before the journal is made, so a table that cannot be written
    // leaves no new journal behind (which a rerun would then refuse as existing).
    const std::string table_path = race::experiment_table_path(s.journal_path);
    if (const std::string problem = base::check_writable(table_path); !problem.empty())
      throw race::RaceError(fmt::format("race: the experiments table {}: {}", table_path, problem));
    if (s.journal) {
      race::check_journal_header(header, *s.journal, o.resume);
      s.writer =
          std::make_unique<race::JournalWriter>(o.resume, race::JournalWriter::Mode::kAppend);
    } else {
      s.writer =
          std::make_unique<race::JournalWriter>(o.journal, race::JournalWriter::Mode::kCreate);
      s.writer->write(header);
    }
    s.table = std::make_unique<race::ExperimentTable>(table_path);
    if (s.journal) {
      for (const race::JournalExperiment& e : s.journal->experiments) s.table->write(e);
    }
    s.writer->mirror_to(s.table.get());
  }

  return s;
}

namespace {

// The debug level's line per experiment, as each result arrives: a streaming evaluator like
// the one it wraps, so the journal behind it still records every experiment as it finishes.
class LoggingEvaluator final : public race::StreamingEvaluator {
 public:
  explicit LoggingEvaluator(std::unique_ptr<race::Evaluator> inner) : inner_(std::move(inner)) {}
  using race::StreamingEvaluator::evaluate;
  std::vector<race::Result> evaluate(const std::vector<race::Experiment>& batch,
                                     const Listener& on_result) override {
    const auto report = [&](std::size_t k, const race::Result& r) {
      log_debug(fmt::format("experiment: configuration {} on instance {} ({}, seed {}): cost {}{}",
                            race::id_of(batch[k]), race::iid_of(batch[k]),
                            race::escape_control_characters(batch[k].instance), batch[k].seed,
                            format_number(r.cost),
                            r.time ? fmt::format(", time {}", format_number(*r.time)) : ""));
      if (on_result) on_result(k, r);
    };
    if (auto* streaming = dynamic_cast<race::StreamingEvaluator*>(inner_.get()))
      return streaming->evaluate(batch, report);
    std::vector<race::Result> results = inner_->evaluate(batch);
    for (std::size_t k = 0; k < batch.size() && k < results.size(); ++k) report(k, results[k]);
    return results;
  }
  bool reevaluates() const override { return inner_->reevaluates(); }

 private:
  std::unique_ptr<race::Evaluator> inner_;
};

}  // namespace

RaceEvaluators make_race_evaluators(const RaceSetup& setup) {
  RaceEvaluators e;
  if (setup.evaluator_name == "builtin") {
    auto builtin = std::make_unique<BuiltinEvaluator>(std::max(1, setup.scenario.parallel));
    builtin->set_stop_flag(&StopSignals::stop_flag());
    if (setup.scenario.max_time > 0) builtin->report_cpu_time(setup.scenario.min_measurable_time);
    e.evaluator = std::move(builtin);
  } else {
    race::ProcessEvaluatorOptions process_options =
        race::process_options(setup.scenario, setup.timeout);
    process_options.heartbeat_seconds = setup.heartbeat;
    if (setup.scenario.aclib) process_options.aclib_space = &setup.space;
    process_options.log = [](const std::string& line) {
      log_warn(fmt::format("automode race: {}", line));
    };
    if (log_enabled(spdlog::level::trace))
      process_options.trace = [](const std::string& command) {
        log_trace(fmt::format("target-runner: {}", command));
      };
    race::ProcessEvaluatorOptions evaluator_options =
        race::evaluator_options(process_options, setup.scenario.target_evaluator);
    if (evaluator_options.trace)
      evaluator_options.trace = [](const std::string& command) {
        log_trace(fmt::format("target-evaluator: {}", command));
      };
    auto process = std::make_unique<race::ProcessEvaluator>(std::move(process_options));
    process->set_stop_flag(&StopSignals::stop_flag());
    if (setup.scenario.target_evaluator.empty()) {
      e.evaluator = std::move(process);
    } else {
      // irace's targetEvaluator: the runner runs, the evaluator scores (docs/target-runners.md).
      auto evaluator = std::make_unique<race::ProcessEvaluator>(std::move(evaluator_options));
      evaluator->set_stop_flag(&StopSignals::stop_flag());
      e.evaluator =
          std::make_unique<race::ReevaluatingEvaluator>(std::move(process), std::move(evaluator));
    }
  }
  if (setup.mpi && setup.mpi_rank == 0) {
    e.local = std::move(e.evaluator);
    e.evaluator = make_mpi_evaluator(*e.local, e.mpi);
  }
  if (log_enabled(spdlog::level::debug))
    e.evaluator = std::make_unique<LoggingEvaluator>(std::move(e.evaluator));
  if (setup.writer) {
    static const std::vector<race::JournalExperiment> kNone;
    e.journaled = std::make_unique<race::JournalEvaluator>(
        *e.evaluator, *setup.writer, setup.journal ? setup.journal->experiments : kNone);
    // Until the first race starts: the time estimation's experiments (iteration 0, as in
    // irace's experimentLog).
    e.journaled->set_position(0, 0);
  }
  return e;
}

}  // namespace automode::runner

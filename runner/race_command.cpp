#include "runner/race_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <tuple>

#include "base/files.hpp"
#include "base/numbers.hpp"
#include "race/error.hpp"
#include "race/iterated_race.hpp"
#include "race/journal.hpp"
#include "race/parameters.hpp"
#include "race/process_evaluator.hpp"
#include "race/progress.hpp"
#include "race/r_print.hpp"
#include "race/scenario.hpp"
#include "runner/builtin_evaluator.hpp"
#include "runner/cli_support.hpp"
#include "runner/numbers.hpp"
#include "runner/stop_signals.hpp"

namespace automode::runner {
namespace {

constexpr const char* kHelp =
    "Usage: automode race --scenario FILE [options] [irace options]\n"
    "\n"
    "Tunes the parameters of an irace 3.5 scenario with irace's iterated race, or with\n"
    "AutoMoDe-Vanilla's F-Race (one race of B/6 uniformly sampled candidates).\n"
    "Prints the plan, a progress line per race step (with the ETA) and a line per iteration\n"
    "on stderr, and irace's final \"# Best configurations\" table and \"# Best configurations\n"
    "as commandlines\" on stdout.\n"
    "\n"
    "Options:\n"
    "  --scenario FILE         irace scenario file (required)\n"
    "  --mode irace|frace      algorithm (default: the scenario's .automode_mode, else irace)\n"
    "  --evaluator builtin|process\n"
    "                          builtin: automode's PFSMs simulated in-process; process: the\n"
    "                          scenario's targetRunner (default: .automode_evaluator, else\n"
    "                          process)\n"
    "  --no-cap                lift irace's cap of 1024 configurations per iteration\n"
    "  --verbose               print irace's race table (one row per step) on stderr\n"
    "  --summary FILE.json     write a JSON summary (elites, mean costs, stop reason, budget)\n"
    "  --journal FILE.jsonl    record every finished experiment (and each iteration as it\n"
    "                          ends) in a new journal, so an interrupted run can be resumed\n"
    "  --resume FILE.jsonl     continue the run of that journal: give the same --scenario and\n"
    "                          overrides (--parallel and --evaluator may change); experiments\n"
    "                          in the journal are not run again, new ones are appended;\n"
    "                          the iterations the journal records must end the same again\n"
    "  --timeout SECONDS       process evaluator: kill a target-runner call (its process\n"
    "                          group) after this long, then retry it targetRunnerRetries\n"
    "                          times (default: the scenario's .automode_timeout, else none)\n"
    "  --heartbeat SECONDS     process evaluator: at most one line this often naming the calls\n"
    "                          running longer than this and 10x the median call (default:\n"
    "                          .automode_heartbeat, else 60; 0 = none)\n"
    "\n"
    "Ctrl-C, SIGTERM and SIGHUP stop the race cleanly (exit status 128 + the signal: 130,\n"
    "143, 129): running target-runners are killed with their process groups, finished\n"
    "experiments stay in the journal and the command to resume is printed. A second signal\n"
    "of the same kind kills at once. A cost of Inf or -Inf (also 1e309) rejects the\n"
    "configuration at once, as in irace: a warning names it, and it is never sampled again.\n"
    "docs/target-runners.md has the details.\n"
    "\n"
    "irace options override the scenario file, with irace's names: --max-experiments N,\n"
    "--parallel N, --seed S, --first-test N, --each-test N, --confidence X, --iterations N,\n"
    "--min-survival N, --num-configurations N, --elitist 0|1, --test-type T, --digits N, ...\n"
    "(--opt value or --opt=value).\n"
    "\n"
    "Numbers: the files, irace options and target-runner output follow R's grammar,\n"
    "--timeout and --heartbeat automode's strict decimal one: docs/numbers.md\n";


using race::duration_text;

struct Options {
  std::string scenario, mode, evaluator, summary, journal, resume;
  bool summary_given = false, journal_given = false, resume_given = false;
  std::optional<double> timeout, heartbeat;
  bool verbose = false, no_cap = false, help = false;
  std::vector<std::string> overrides;
};

Options parse_options(const std::vector<std::string>& args) {
  Options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    std::string flag = a, value;
    bool inline_value = false;
    if (const auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
      flag = a.substr(0, eq);
      value = a.substr(eq + 1);
      inline_value = true;
    }
    auto take = [&]() -> std::string {
      if (inline_value) return value;
      if (i + 1 >= args.size()) throw race::RaceError(fmt::format("race: {} needs a value", flag));
      return args[++i];
    };
    if (flag == "--help" || flag == "-h") {
      o.help = true;
    } else if (flag == "--scenario" || flag == "-s") {
      o.scenario = take();
    } else if (flag == "--mode") {
      o.mode = take();
    } else if (flag == "--evaluator") {
      o.evaluator = take();
    } else if (flag == "--summary") {
      o.summary = take();
      o.summary_given = true;
    } else if (flag == "--journal") {
      o.journal = take();
      o.journal_given = true;
    } else if (flag == "--resume") {
      o.resume = take();
      o.resume_given = true;
    } else if (flag == "--timeout" || flag == "--heartbeat") {
      // automode's own flags: our grammar (docs/numbers.md), seconds in [0, 1e9].
      const auto seconds =
          base::parse_real(take(), base::Grammar::kOurs, 0.0, 1e9, "race: " + flag);
      if (!seconds) throw race::RaceError(seconds.error);
      (flag == "--timeout" ? o.timeout : o.heartbeat) = seconds.value;
    } else if (flag == "--verbose" || flag == "-v") {
      o.verbose = true;
    } else if (flag == "--no-cap") {
      o.no_cap = true;
    } else {
      o.overrides.push_back(a);
    }
  }
  return o;
}

// Finished experiments in the journal: those read at the start plus those run since.
std::size_t journal_count(const race::JournalEvaluator& e,
                          const std::optional<race::Journal>& read) {
  return (read ? read->experiments.size() : 0) + e.run();
}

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

// The files the race writes, checked before it starts (docs/journals.md, docs/outputs.md): no
// empty path (which would run silently without a journal or summary), a new journal only
// where nothing is yet and never on a directory or special file, a summary where it can be
// written.
void check_output_paths(const Options& o) {
  for (const auto& [given, path, flag] : {std::tuple{o.journal_given, &o.journal, "--journal"},
                                         std::tuple{o.resume_given, &o.resume, "--resume"},
                                         std::tuple{o.summary_given, &o.summary, "--summary"}})
    if (given && path->empty()) throw race::RaceError(fmt::format("race: {}: empty path", flag));
  if (!o.journal.empty() && o.resume.empty()) {
    const base::FileKind kind = base::file_kind(o.journal);
    if (kind == base::FileKind::kRegular)
      throw race::RaceError(fmt::format(
          "race: journal {} exists (continue it with --resume {}, or remove it)", o.journal,
          o.journal));
    if (kind != base::FileKind::kMissing)
      throw race::RaceError(fmt::format("race: --journal {}: is {}, not a journal file",
                                        o.journal, base::file_kind_name(kind)));
  }
  if (!o.summary.empty())
    if (const std::string problem = base::check_writable(o.summary); !problem.empty())
      throw race::RaceError(fmt::format("race: --summary {}: {}", o.summary, problem));
}

// The arguments again, for the "resume with" line (shell-quoted).
std::string resume_command(const std::vector<std::string>& args, const std::string& journal) {
  std::vector<std::string> argv{"automode", "race", "--resume", journal};
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--journal" || a == "--resume") {
      ++i;
      continue;
    }
    if (a.rfind("--journal=", 0) == 0 || a.rfind("--resume=", 0) == 0) continue;
    argv.push_back(a);
  }
  return race::shell_quote(argv);
}

}  // namespace

int cmd_race(const std::vector<std::string>& args) {
  const Options o = parse_options(args);
  if (o.help) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (o.scenario.empty())
    throw race::RaceError(o.resume.empty()
                              ? "race: missing --scenario FILE"
                              : "race: --resume needs the run's --scenario FILE (and overrides)");
  if (!o.journal.empty() && !o.resume.empty() && o.journal != o.resume)
    throw race::RaceError("race: --resume appends to its journal; do not give --journal too");
  check_output_paths(o);
  race::Scenario scenario = race::read_scenario(o.scenario);
  race::apply_overrides(scenario, o.overrides);
  scenario.validate();

  const std::string mode_name = !o.mode.empty() ? o.mode : extra(scenario, ".automode_mode");
  race::IteratedRaceOptions options;
  if (mode_name.empty() || mode_name == "irace") {
    options.mode = race::Mode::kIrace;
  } else if (mode_name == "frace") {
    options.mode = race::Mode::kFRace;
  } else {
    throw race::RaceError(fmt::format("race: mode \"{}\" is not irace or frace", mode_name));
  }
  options.lift_cap = o.no_cap;
  std::string evaluator_name =
      !o.evaluator.empty() ? o.evaluator : extra(scenario, ".automode_evaluator");
  if (evaluator_name.empty()) evaluator_name = "process";
  if (evaluator_name != "builtin" && evaluator_name != "process")
    throw race::RaceError(
        fmt::format("race: evaluator \"{}\" is not builtin or process", evaluator_name));

  const race::ParameterSpace space = race::read_parameters(scenario.parameter_file, scenario.digits);
  race::Forbidden forbidden;
  if (!scenario.forbidden_file.empty())
    forbidden = race::read_forbidden(scenario.forbidden_file, space);
  std::vector<race::Configuration> initial;
  if (!scenario.configurations_file.empty()) {
    const race::ConfigurationsFile file =
        race::read_configurations(scenario.configurations_file, space, forbidden);
    for (std::size_t k = 0; k < file.configurations.size(); ++k) {
      if (std::find(file.forbidden.begin(), file.forbidden.end(), k) != file.forbidden.end()) {
        std::fputs(fmt::format("automode race: warning: {}:{}: forbidden configuration dropped\n",
                               scenario.configurations_file, file.lines[k])
                       .c_str(),
                   stderr);
        continue;
      }
      initial.push_back(file.configurations[k]);
    }
  }
  const std::vector<std::string> instances = race::train_instances(scenario);
  // Resuming: read the journal first (a seed drawn at random is taken from its header).
  std::optional<race::Journal> journal;
  if (!o.resume.empty()) {
    journal = race::read_journal(o.resume);
    if (!journal->checksums)
      std::fputs(fmt::format("automode race: warning: {} has no checksums (written before "
                             "automode checked its lines): resuming without checking them\n",
                             o.resume)
                     .c_str(),
                 stderr);
    if (!scenario.seed && journal->header && journal->header->seed)
      scenario.seed = journal->header->seed;
    race::check_journal_iterations(*journal, o.resume);
  }
  options.seed = scenario.seed ? static_cast<std::uint64_t>(*scenario.seed)
                               : static_cast<std::uint64_t>(std::random_device{}() & 0x7fffffff);
  const std::string journal_path = !o.resume.empty() ? o.resume : o.journal;
  std::unique_ptr<race::JournalWriter> writer;
  if (!journal_path.empty()) {
    // The seed goes in the header even when drawn, so a resume replays the same race.
    race::Scenario seeded = scenario;
    seeded.seed = static_cast<std::int64_t>(options.seed);
    race::JournalHeader header =
        race::journal_header(seeded, options.mode == race::Mode::kFRace ? "frace" : "irace");
    header.setup = setup_fingerprint(scenario, instances, initial, space, o.no_cap);
    if (journal) {
      race::check_journal_header(header, *journal, o.resume);
      writer = std::make_unique<race::JournalWriter>(o.resume, race::JournalWriter::Mode::kAppend);
    } else {
      writer = std::make_unique<race::JournalWriter>(o.journal, race::JournalWriter::Mode::kCreate);
      writer->write(header);
    }
  }

  // The timeout and the heartbeat: the command line, else the scenario's variables.
  const double timeout =
      o.timeout ? *o.timeout : race::extra_seconds(scenario, ".automode_timeout").value_or(0.0);
  const double heartbeat =
      o.heartbeat ? *o.heartbeat
                  : race::extra_seconds(scenario, ".automode_heartbeat").value_or(60.0);

  StopSignals stop_signals;
  std::unique_ptr<race::Evaluator> evaluator;
  const int threads = std::max(1, scenario.parallel);
  if (evaluator_name == "builtin") {
    auto builtin = std::make_unique<BuiltinEvaluator>(threads);
    builtin->set_stop_flag(&StopSignals::stop_flag());
    evaluator = std::move(builtin);
  } else {
    race::ProcessEvaluatorOptions process_options = race::process_options(scenario, timeout);
    process_options.heartbeat_seconds = heartbeat;
    process_options.log = [](const std::string& line) {
      std::fputs(fmt::format("automode race: {}\n", line).c_str(), stderr);
    };
    auto process = std::make_unique<race::ProcessEvaluator>(std::move(process_options));
    process->set_stop_flag(&StopSignals::stop_flag());
    evaluator = std::move(process);
  }
  std::unique_ptr<race::JournalEvaluator> journaled;
  if (writer) {
    static const std::vector<race::JournalExperiment> kNone;
    journaled = std::make_unique<race::JournalEvaluator>(
        *evaluator, *writer, journal ? journal->experiments : kNone);
    journaled->set_position(1, 1);
  }
  race::Evaluator& used_evaluator = journaled ? *journaled : *evaluator;

  // The plan, up front.
  const race::RacePlan plan = race::plan_race(scenario, space, instances.size(), options);
  std::string budgets;
  for (std::int64_t b : plan.iteration_budgets) budgets += fmt::format(" {}", b);
  std::fputs(
      fmt::format("# automode race: {} mode, seed {}, {} evaluator, {} thread{}\n"
                  "# plan: budget {} experiments, d = {} parameters, {} instance{}\n"
                  "# plan: N_iter = {}{}, N_min = {}, B_j estimates:{}, N_1 = {}{}\n",
                  plan.mode == race::Mode::kFRace ? "F-Race" : "iterated-race", options.seed,
                  evaluator_name, threads, threads == 1 ? "" : "s", plan.budget, plan.dimension,
                  plan.instances, plan.instances == 1 ? "" : "s", plan.n_iterations,
                  plan.mode == race::Mode::kIrace && scenario.nb_iterations == 0
                      ? " (a minimum: iterations go on while the budget lasts)"
                      : "",
                  plan.min_survivors, budgets, plan.first_configurations,
                  plan.mode == race::Mode::kFRace ? " (B/6, no cap)" : "")
          .c_str(),
      stderr);
  if (evaluator_name == "process")
    std::fputs(fmt::format("# target-runner: {}, timeout {}, {} retr{}, heartbeat {}\n",
                           scenario.target_runner,
                           timeout > 0 ? fmt::format("{} s per call", format_number(timeout))
                                       : std::string("none"),
                           scenario.target_runner_retries,
                           scenario.target_runner_retries == 1 ? "y" : "ies",
                           heartbeat > 0 ? fmt::format("every {} s", format_number(heartbeat))
                                         : std::string("off"))
                   .c_str(),
               stderr);
  if (journal) {
    std::string done = "none";
    if (!journal->iterations.empty()) {
      const race::JournalIteration& last = journal->iterations.back();
      done = fmt::format("1-{} (after {} experiments)", last.iteration, last.experiments_used);
    }
    std::fputs(fmt::format("# resume: {} finished experiments in {}; finished iterations: {}; "
                           "replaying the race\n",
                           journal->experiments.size(), o.resume, done)
                   .c_str(),
               stderr);
  }
  if (o.verbose)
    std::fputs("# iteration step marker  alive  best  best-mean  experiments  elapsed\n", stderr);

  int current_iteration = 1;
  auto on_step = [&](const race::RaceProgress& p) {
    current_iteration = p.iteration;
    for (const race::Rejection& r : p.step.rejected)
      std::fputs(fmt::format("automode race: warning: configuration {} rejected: cost {} on "
                             "instance {} ({}, seed {}); as in irace, it leaves the race and is "
                             "never sampled again\n",
                             r.configuration_id, r.cost > 0 ? "Inf" : "-Inf", r.instance_index,
                             race::escape_control_characters(r.instance), r.seed)
                     .c_str(),
                 stderr);
    if (journaled) journaled->set_position(p.iteration, p.step.step + 1);
    // Experiments answered from a journal take no time: the pace is that of those run.
    const std::int64_t run = journaled ? static_cast<std::int64_t>(journaled->run()) : p.used;
    const double eta = race::eta_seconds(p.elapsed, run, p.budget - p.used);
    if (o.verbose)
      std::fputs(fmt::format("|{:>3}|{:>5}|{}|{:>6}|{:>6}|{:>12}|{:>8}|{:>8}|\n", p.iteration,
                             p.step.step, p.step.marker, p.step.alive, p.step.best_id,
                             format_number(p.step.best_mean), p.step.experiments,
                             duration_text(p.elapsed))
                     .c_str(),
                 stderr);
    std::fputs(fmt::format("iteration {} step {}: budget {}/{}, alive {}, best {} (mean {}), "
                           "elapsed {}, ETA {}\n",
                           p.iteration, p.step.step, p.used, p.budget, p.step.alive,
                           p.step.best_id, format_number(p.step.best_mean),
                           duration_text(p.elapsed), duration_text(eta))
                   .c_str(),
               stderr);
  };
  // Each iteration's record goes to the journal as the iteration ends; a resumed run checks
  // the records the journal already holds instead.
  std::size_t iterations_confirmed = 0;
  auto on_iteration = [&](const race::IterationRecord& r) {
    current_iteration = r.iteration + 1;
    if (journaled) journaled->set_position(r.iteration + 1, 1);
    std::string elites;
    for (std::size_t k = 0; k < r.elites.size(); ++k)
      elites += fmt::format("{}{} ({})", k == 0 ? "" : ", ", r.elites[k],
                            format_number(r.elite_means[k]));
    std::fputs(fmt::format("# iteration {} ended: {} configurations, {} experiments (budget {}), "
                           "used {}/{}; elites {}\n",
                           r.iteration, r.configurations, r.experiments, r.budget,
                           r.experiments_used, plan.budget, elites.empty() ? "none" : elites)
                   .c_str(),
               stderr);
    if (!writer) return;
    const race::JournalIteration record{r.iteration, r.elites, r.experiments_used, r.elite_means};
    if (journal && race::check_journal_iteration(*journal, record, journal_path)) {
      ++iterations_confirmed;
      return;
    }
    writer->write(record);
  };
  race::IteratedRaceResult result;
  try {
    result = race::iterated_race(scenario, space, forbidden, initial, instances, used_evaluator,
                                 options, on_step, on_iteration);
  } catch (const std::exception& error) {
    if (!StopSignals::stop_flag().load()) throw;
    const int signal = StopSignals::received();
    std::fflush(stdout);
    std::fputs(
        fmt::format("automode race: {} received: {}\n", StopSignals::name(signal), error.what())
            .c_str(),
        stderr);
    if (journaled)
      std::fputs(fmt::format("automode race: interrupted in iteration {}; {} finished experiments "
                             "are in {}; resume with: {}\n",
                             current_iteration, journal_count(*journaled, journal), journal_path,
                             resume_command(args, journal_path))
                     .c_str(),
                 stderr);
    else
      std::fputs("automode race: interrupted (no --journal was given: nothing to resume)\n",
                 stderr);
    return StopSignals::exit_status(signal);
  }
  std::size_t from_journal = 0, run_now = static_cast<std::size_t>(result.experiments);
  if (journaled) {
    from_journal = journaled->answered_from_journal();
    run_now = journaled->run();
    std::string confirmed;
    if (journal)
      confirmed = fmt::format("; {} of its {} iteration records confirmed by the replay",
                              iterations_confirmed, journal->iterations.size());
    std::fputs(fmt::format("# Journal {}: {} experiments answered from the journal, {} run{}\n",
                           journal_path, from_journal, run_now, confirmed)
                   .c_str(),
               stderr);
    if (journal && iterations_confirmed < journal->iterations.size())
      std::fputs(fmt::format("automode race: warning: {} records {} iterations but the replay "
                             "ended after {}\n",
                             journal_path, journal->iterations.size(), result.iterations.size())
                     .c_str(),
                 stderr);
  }

  std::fputs(fmt::format("# Stop: {}\n# Experiments used: {} of {}\n", result.stop_reason,
                         result.experiments, plan.budget)
                 .c_str(),
             stderr);
  if (result.elite_ids.empty() && !result.rejected.empty()) {
    std::string ids;
    for (std::size_t k = 0; k < result.rejected.size(); ++k)
      ids += fmt::format("{}{}", k == 0 ? "" : ", ", result.rejected[k]);
    throw race::RaceError(fmt::format(
        "race: every configuration raced was rejected for an infinite cost (the target-runner "
        "printed Inf, -Inf or a number beyond 1.8e308 for configurations {}); irace 3.5 stops "
        "the same way: check what the target-runner prints",
        ids));
  }
  if (result.elite_ids.empty())
    throw race::RaceError(fmt::format("race: no configuration survived ({})", result.stop_reason));
  std::size_t width = 0;
  for (int id : result.elite_ids) width = std::max(width, std::to_string(id).size());
  // irace's two final sections, worded as irace 3.5 words them.
  const bool by_ranks = race::parse_test_type(scenario.test_type) == race::TestType::kFriedman;
  std::string out = fmt::format(
      "# Best configurations (first number is the configuration ID; listed from best to worst "
      "according to the {}):\n",
      by_ranks ? "sum of ranks" : "mean value");
  out += race::configurations_table(space, result.elite_ids, result.elites);
  out +=
      "# Best configurations as commandlines (first number is the configuration ID; same order "
      "as above):\n";
  for (std::size_t k = 0; k < result.elite_ids.size(); ++k)
    out += fmt::format("{:<{}}  {}\n", result.elite_ids[k], width,
                       space.command_line(result.elites[k]));
  std::fputs(out.c_str(), stdout);
  std::fflush(stdout);
  for (std::size_t k = 0; k < result.elite_ids.size(); ++k)
    std::fputs(fmt::format("# elite {}: mean cost {} over {} experiments\n", result.elite_ids[k],
                           format_number(result.elite_means[k]), result.elite_experiments[k])
                   .c_str(),
               stderr);

  if (!o.summary.empty()) {
    nlohmann::json j;
    j["mode"] = plan.mode == race::Mode::kFRace ? "frace" : "irace";
    j["seed"] = options.seed;
    j["budget"] = plan.budget;
    j["experiments"] = result.experiments;
    j["stop_reason"] = result.stop_reason;
    j["plan"] = {{"n_iterations", plan.n_iterations},
                 {"min_survivors", plan.min_survivors},
                 {"iteration_budgets", plan.iteration_budgets},
                 {"first_configurations", plan.first_configurations},
                 {"dimension", plan.dimension}};
    nlohmann::json elites = nlohmann::json::array();
    for (std::size_t k = 0; k < result.elite_ids.size(); ++k)
      elites.push_back({{"id", result.elite_ids[k]},
                        {"mean_cost", result.elite_means[k]},
                        {"experiments", result.elite_experiments[k]},
                        {"command_line", space.command_line(result.elites[k])}});
    j["elites"] = elites;
    nlohmann::json iterations = nlohmann::json::array();
    for (const race::IterationRecord& r : result.iterations)
      iterations.push_back({{"iteration", r.iteration},
                            {"budget", r.budget},
                            {"configurations", r.configurations},
                            {"experiments", r.experiments},
                            {"soft_restart", r.soft_restart},
                            {"elites", r.elites}});
    j["iterations"] = iterations;
    j["rejected"] = result.rejected;
    j["evaluator"] = evaluator_name;
    j["from_journal"] = from_journal;
    j["run"] = run_now;
    if (!journal_path.empty()) j["journal"] = journal_path;
    write_file_atomically(o.summary, j.dump(2) + "\n");
  }
  return 0;
}

}  // namespace automode::runner

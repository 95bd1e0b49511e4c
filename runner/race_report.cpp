#include "runner/race_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "race/budget.hpp"
#include "race/error.hpp"
#include "race/process_evaluator.hpp"
#include "race/progress.hpp"
#include "race/r_print.hpp"
#include "runner/cli_support.hpp"
#include "runner/console.hpp"
#include "runner/log.hpp"
#include "runner/numbers.hpp"
#include "runner/stop_signals.hpp"

namespace automode::runner {
namespace {

using race::duration_text;

// Plans and summaries: the info level (runner/log.hpp), above the progress line.
void say(const std::string& text) { log_info(text); }

// The progress line, at the info level.
void progress(const std::string& line, std::int64_t used, std::int64_t total) {
  if (log_enabled(spdlog::level::info)) Console::err().progress(line, used, total);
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

RaceReporter::RaceReporter(const RaceCommandOptions& options, const RaceSetup& setup,
                           race::JournalEvaluator* journaled)
    : options_(options),
      setup_(setup),
      journaled_(journaled),
      plan_(race::plan_race(setup.scenario, setup.space, setup.instances.size(), setup.options)) {
  if (options.irace_output) irace_.emplace(setup);
}

void RaceReporter::plan() const {
  const race::Scenario& scenario = setup_.scenario;
  if (scenario.quiet) return;
  const int threads = std::max(1, scenario.parallel);
  // "builtin evaluator, 2 threads"; under MPI "builtin evaluator on 3 MPI ranks, 1 thread each".
  const std::string evaluator =
      setup_.mpi
          ? fmt::format("{} evaluator on {} MPI ranks, {} thread{} each", setup_.evaluator_name,
                        setup_.mpi_size, threads, threads == 1 ? "" : "s")
          : fmt::format("{} evaluator, {} thread{}", setup_.evaluator_name, threads,
                        threads == 1 ? "" : "s");
  std::string budgets;
  for (std::int64_t b : plan_.iteration_budgets) budgets += fmt::format(" {}", b);
  if (plan_.max_time > 0) {
    // A time budget: the experiments follow from the estimation's times (docs/race.md).
    say(fmt::format(
        "# automode race: iterated-race mode, seed {}, {}\n"
        "# plan: budget maxTime {} s (the first {} s, budgetEstimation {}, estimate the time "
        "per experiment), d = {} parameters, {} instance{}\n"
        "# plan: N_iter = {}{}, N_min = {}\n",
        setup_.options.seed, evaluator, plan_.max_time,
        race::estimation_time(plan_.max_time, scenario.budget_estimation),
        format_number(scenario.budget_estimation), plan_.dimension, plan_.instances,
        plan_.instances == 1 ? "" : "s", plan_.n_iterations,
        scenario.nb_iterations == 0 ? " (a minimum: iterations go on while the budget lasts)" : "",
        plan_.min_survivors));
  } else {
    say(
        fmt::format("# automode race: {} mode, seed {}, {}\n"
                    "# plan: budget {} experiments, d = {} parameters, {} instance{}\n"
                    "# plan: N_iter = {}{}, N_min = {}, B_j estimates:{}, N_1 = {}{}\n",
                    plan_.mode == race::Mode::kFRace ? "F-Race" : "iterated-race",
                    setup_.options.seed, evaluator, plan_.budget, plan_.dimension, plan_.instances,
                    plan_.instances == 1 ? "" : "s", plan_.n_iterations,
                    plan_.mode == race::Mode::kIrace && scenario.nb_iterations == 0
                        ? " (a minimum: iterations go on while the budget lasts)"
                        : "",
                    plan_.min_survivors, budgets, plan_.first_configurations,
                    plan_.mode == race::Mode::kFRace ? " (B/6, no cap)" : ""));
  }
  if (setup_.evaluator_name == "process")
    say(fmt::format(
        "# target-runner: {}, timeout {}, {} retr{}, heartbeat {}\n", scenario.target_runner,
        setup_.timeout > 0 ? fmt::format("{} s per call", format_number(setup_.timeout))
                           : std::string("none"),
        scenario.target_runner_retries, scenario.target_runner_retries == 1 ? "y" : "ies",
        setup_.heartbeat > 0 ? fmt::format("every {} s", format_number(setup_.heartbeat))
                             : std::string("off")));
  if (setup_.journal) {
    std::string done = "none";
    if (!setup_.journal->iterations.empty()) {
      const race::JournalIteration& last = setup_.journal->iterations.back();
      done = fmt::format("1-{} (after {} experiments)", last.iteration, last.experiments_used);
    }
    say(
        fmt::format("# resume: {} finished experiments in {}; finished iterations: {}; "
                    "replaying the race\n",
                    setup_.journal->experiments.size(), options_.resume, done));
  }
  if (irace_) irace_->preamble();
  if (options_.verbose)
    say(setup_.scenario.capping
            ? "# iteration step marker  alive  best  best-mean  experiments  elapsed  bound  "
              "rho  KenW  Qvar\n"
            : "# iteration step marker  alive  best  best-mean  experiments  elapsed  rho  KenW  "
              "Qvar\n");
}

void RaceReporter::step(const race::RaceProgress& p) {
  current_iteration_ = p.iteration;
  for (const race::Rejection& r : p.step.rejected)
    log_warn(
        fmt::format("automode race: warning: configuration {} rejected: cost {} on "
                    "instance {} ({}, seed {}); as in irace, it leaves the race and is "
                    "never sampled again\n",
                    r.configuration_id, r.cost > 0 ? "Inf" : "-Inf", r.instance_index,
                    race::escape_control_characters(r.instance), r.seed));
  if (journaled_) journaled_->set_position(p.iteration, p.step.step + 1);
  if (irace_) irace_->step(p.step);
  if (setup_.scenario.quiet) return;
  // Experiments answered from a journal take no time: the pace is that of those run.
  const std::int64_t run = journaled_ ? static_cast<std::int64_t>(journaled_->run()) : p.used;
  const double eta = race::eta_seconds(p.elapsed, run, p.budget - p.used);
  if (options_.verbose) {
    // Under capping, the elites' bound as irace's table prints it (NA when none was computed).
    const std::string bound = !setup_.scenario.capping   ? ""
                              : std::isnan(p.step.bound) ? "      NA|"
                                                         : fmt::format("{:8.2f}|", p.step.bound);
    // irace's last three columns, printed as irace prints them.
    const std::string concordance =
        std::isnan(p.step.kendall_w)
            ? "   NA|  NA|    NA|"
            : fmt::format("{:+4.2f}|{:.2f}|{:.4f}|", p.step.rho, p.step.kendall_w, p.step.qvar);
    say(fmt::format("|{:>3}|{:>5}|{}|{:>6}|{:>6}|{:>12}|{:>8}|{:>8}|{}{}\n", p.iteration,
                    p.step.step, p.step.marker, p.step.alive, p.step.best_id,
                    human_number(p.step.best_mean), p.step.experiments, duration_text(p.elapsed),
                    bound, concordance));
  }
  progress(
      fmt::format("iteration {} step {}: budget {}/{}, alive {}, best {} (mean {}), "
                  "elapsed {}, ETA {}",
                  p.iteration, p.step.step, p.used, p.budget, p.step.alive, p.step.best_id,
                  human_number(p.step.best_mean), duration_text(p.elapsed), duration_text(eta)),
      p.used, p.budget);
}

void RaceReporter::loop(const race::LoopState& state) {
  if (journaled_ && state.event == race::LoopState::Event::kStart)
    journaled_->set_position(state.iteration, 1);
  if (irace_) irace_->loop(state);
}

void RaceReporter::race_end(const race::IteratedRaceResult& so_far) const {
  if (irace_) irace_->race_end(so_far);
}

void RaceReporter::estimation(const race::TimeEstimation& e) const {
  if (irace_) irace_->estimation(e);
  if (e.n_iterations < plan_.n_iterations)
    log_warn(fmt::format(
        "automode race: warning: with the estimated time per experiment ({} s) the budget is "
        "too small for {} iterations: the race runs {} (as irace, which assumes the estimate "
        "too high; if it is right, the results may be no better than random sampling)\n",
        format_number(e.bound_estimate), plan_.n_iterations, e.n_iterations));
  if (setup_.scenario.quiet) return;
  say(fmt::format(
      "# time estimation: {} configurations on {} instances, {} experiments, {} s of {}; mean "
      "time per experiment {} s; time used {} s, left {} s, budget left {} experiments; N_iter "
      "= {}\n",
      e.configurations, e.instances, e.experiments, format_number(e.measured_time),
      e.estimation_time, format_number(e.bound_estimate), format_number(e.time_used),
      format_number(static_cast<double>(plan_.max_time) - e.time_used), e.remaining,
      e.n_iterations));
}

void RaceReporter::iteration(const race::IterationRecord& r) {
  current_iteration_ = r.iteration + 1;
  if (journaled_) journaled_->set_position(r.iteration + 1, 1);
  if (!setup_.scenario.quiet) {
    std::string elites;
    for (std::size_t k = 0; k < r.elites.size(); ++k)
      elites +=
          fmt::format("{}{} ({})", k == 0 ? "" : ", ", r.elites[k], human_number(r.elite_means[k]));
    const std::string used =
        plan_.max_time > 0
            ? fmt::format(
                  "used {}, time {} s of {} (mean {} s per experiment, {} experiments "
                  "left)",
                  r.experiments_used, format_number(r.time_used), plan_.max_time,
                  format_number(r.bound_estimate), r.remaining)
            : fmt::format("used {}/{}", r.experiments_used, plan_.budget);
    say(
        fmt::format("# iteration {} ended: {} configurations, {} experiments (budget {}), {}; "
                    "elites {}\n",
                    r.iteration, r.configurations, r.experiments, r.budget, used,
                    elites.empty() ? "none" : elites));
  }
  if (!setup_.writer) return;
  // A resumed run checks the records the journal already holds instead of writing them.
  const race::JournalIteration record{r.iteration, r.elites, r.experiments_used, r.elite_means};
  if (setup_.journal &&
      race::check_journal_iteration(*setup_.journal, record, setup_.journal_path)) {
    ++iterations_confirmed_;
    return;
  }
  setup_.writer->write(record);
}

int RaceReporter::interrupted(const std::exception& error) const {
  Console::err().end_progress();
  const int signal = StopSignals::received();
  std::fflush(stdout);
  log_warn(
      fmt::format("automode race: {} received: {}\n", StopSignals::name(signal), error.what()));
  if (journaled_) {
    const std::size_t finished =
        (setup_.journal ? setup_.journal->experiments.size() : 0) + journaled_->run();
    // At the error level too: the line the job ends with, and how to go on.
    log_error(
        fmt::format("automode race: interrupted in iteration {}; {} finished experiments "
                    "are in {}; resume with: {}\n",
                    current_iteration_, finished, setup_.journal_path,
                    resume_command(options_.args, setup_.journal_path)));
  } else {
    log_error("automode race: interrupted (no --journal was given: nothing to resume)\n");
  }
  return StopSignals::exit_status(signal);
}

void RaceReporter::finish(const race::IteratedRaceResult& result) const {
  Console::err().end_progress();
  const bool quiet = setup_.scenario.quiet;
  std::size_t from_journal = 0, run_now = static_cast<std::size_t>(result.experiments);
  if (journaled_) {
    from_journal = journaled_->answered_from_journal();
    run_now = journaled_->run();
    std::string confirmed;
    if (setup_.journal)
      confirmed = fmt::format("; {} of its {} iteration records confirmed by the replay",
                              iterations_confirmed_, setup_.journal->iterations.size());
    if (!quiet)
      say(
          fmt::format("# Journal {}: {} experiments answered from the journal, {} run{}; "
                      "every experiment as CSV in {}\n",
                      setup_.journal_path, from_journal, run_now, confirmed,
                      setup_.table ? setup_.table->path() : std::string("-")));
    if (setup_.journal && iterations_confirmed_ < setup_.journal->iterations.size())
      log_warn(fmt::format(
          "automode race: warning: {} records {} iterations but the replay "
          "ended after {}\n",
          setup_.journal_path, setup_.journal->iterations.size(), result.iterations.size()));
  }

  if (!quiet)
    say(fmt::format(
        "# Stop: {}\n# Experiments used: {}\n", result.stop_reason,
        plan_.max_time > 0
            ? fmt::format(
                  "{} (time {} s of maxTime {})", result.experiments,
                  format_number(result.iterations.empty()
                                    ? (result.estimation ? result.estimation->time_used : 0.0)
                                    : result.iterations.back().time_used),
                  plan_.max_time)
            : fmt::format("{} of {}", result.experiments, plan_.budget)));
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
  const race::ParameterSpace& space = setup_.space;
  std::size_t width = 0;
  for (int id : result.elite_ids) width = std::max(width, std::to_string(id).size());
  // irace's two final sections, worded as irace 3.5 words them.
  const bool by_ranks =
      race::parse_test_type(setup_.scenario.test_type) == race::TestType::kFriedman;
  if (irace_) irace_->total_time();
  std::string out = fmt::format(
      "# Best configurations (first number is the configuration ID; listed from best to worst "
      "according to the {}):\n",
      by_ranks ? "sum of ranks" : "mean value");
  // irace's command line prints with options(width = 9999): one row per configuration.
  out += race::configurations_table(space, result.elite_ids, result.elites, 9999);
  out +=
      "# Best configurations as commandlines (first number is the configuration ID; same order "
      "as above):\n";
  for (std::size_t k = 0; k < result.elite_ids.size(); ++k)
    out += fmt::format("{:<{}}  {}\n", result.elite_ids[k], width,
                       space.command_line(result.elites[k]));
  std::fputs(out.c_str(), stdout);
  std::fflush(stdout);
  for (std::size_t k = 0; k < result.elite_ids.size() && !quiet; ++k)
    say(fmt::format("# elite {}: mean cost {} over {} experiments\n", result.elite_ids[k],
                    human_number(result.elite_means[k]), result.elite_experiments[k]));
}

void RaceReporter::testing(const race::TestingResult* testing,
                           const race::IteratedRaceResult& result) const {
  Console::err().end_progress();
  const std::string report =
      testing ? race::testing_report(*testing, setup_.space, result, setup_.scenario.test_nb_elites,
                                     setup_.scenario.test_iteration_elites, setup_.scenario.quiet)
              : std::string();
  if (irace_) {
    irace_->testing(testing ? &report : nullptr);
    return;
  }
  std::fputs(report.c_str(), stdout);
  std::fflush(stdout);
}

void RaceReporter::postselection_start(const race::IteratedRaceResult& result,
                                       std::int64_t budget) {
  if (irace_) irace_->postselection_start(result, budget);
}

void RaceReporter::postselection_step(const race::RaceStep& step, std::int64_t budget) const {
  if (irace_) irace_->postselection_step(step);
  if (setup_.scenario.quiet) return;
  progress(
      fmt::format("post-selection step {}: budget {}/{}, alive {}, best {} (mean {})", step.step,
                  step.experiments, budget, step.alive, step.best_id, human_number(step.best_mean)),
      step.experiments, budget);
}

void RaceReporter::postselection(const race::PostselectionResult& ps,
                                 const race::IteratedRaceResult& result) const {
  Console::err().end_progress();
  if (irace_) {
    irace_->postselection_end(ps, result);
    return;
  }
  std::fputs(race::postselection_report(ps, setup_.scenario, setup_.space, result).c_str(), stdout);
  std::fflush(stdout);
}

void RaceReporter::write_summary(const race::IteratedRaceResult& result,
                                 const race::PostselectionResult* postselection,
                                 const race::TestingResult* testing,
                                 const std::vector<std::uint64_t>* mpi_per_rank) const {
  if (options_.summary.empty()) return;
  const race::ParameterSpace& space = setup_.space;
  std::size_t from_journal = 0, run_now = static_cast<std::size_t>(result.experiments);
  if (journaled_) {
    from_journal = journaled_->answered_from_journal();
    run_now = journaled_->run();
  }
  nlohmann::json j;
  j["mode"] = plan_.mode == race::Mode::kFRace ? "frace" : "irace";
  j["seed"] = setup_.options.seed;
  j["budget"] = plan_.budget;
  if (plan_.max_time > 0) j["max_time"] = plan_.max_time;
  if (result.estimation) {
    const race::TimeEstimation& e = *result.estimation;
    j["estimation"] = {{"estimation_time", e.estimation_time},
                       {"configurations", e.configurations},
                       {"instances", e.instances},
                       {"experiments", e.experiments},
                       {"measured_time", e.measured_time},
                       {"time_used", e.time_used},
                       {"bound_estimate", e.bound_estimate},
                       {"remaining", e.remaining},
                       {"n_iterations", e.n_iterations},
                       {"rejected", e.rejected}};
  }
  j["experiments"] = result.experiments;
  j["stop_reason"] = result.stop_reason;
  j["plan"] = {{"n_iterations", plan_.n_iterations},
               {"min_survivors", plan_.min_survivors},
               {"iteration_budgets", plan_.iteration_budgets},
               {"first_configurations", plan_.first_configurations},
               {"dimension", plan_.dimension}};
  nlohmann::json elites = nlohmann::json::array();
  for (std::size_t k = 0; k < result.elite_ids.size(); ++k)
    elites.push_back({{"id", result.elite_ids[k]},
                      {"mean_cost", result.elite_means[k]},
                      {"experiments", result.elite_experiments[k]},
                      {"command_line", space.command_line(result.elites[k])}});
  j["elites"] = elites;
  nlohmann::json iterations = nlohmann::json::array();
  for (const race::IterationRecord& r : result.iterations) {
    nlohmann::json record = {{"iteration", r.iteration},
                             {"budget", r.budget},
                             {"configurations", r.configurations},
                             {"experiments", r.experiments},
                             {"experiments_used", r.experiments_used},
                             {"soft_restart", r.soft_restart},
                             {"elites", r.elites}};
    if (plan_.max_time > 0) {
      record["time_used"] = r.time_used;
      record["bound_estimate"] = r.bound_estimate;
      record["remaining"] = r.remaining;
    }
    iterations.push_back(record);
  }
  j["iterations"] = iterations;
  j["rejected"] = result.rejected;
  j["evaluator"] = setup_.evaluator_name;
  j["from_journal"] = from_journal;
  j["run"] = run_now;
  if (!setup_.journal_path.empty()) j["journal"] = setup_.journal_path;
  if (postselection) {
    nlohmann::json means = nlohmann::json::array();
    for (double m : postselection->means)
      means.push_back(std::isnan(m) ? nlohmann::json() : nlohmann::json(m));
    j["postselection"] = {{"candidates", postselection->candidates},
                          {"budget", postselection->budget},
                          {"experiments", postselection->outcome.experiments},
                          {"best", postselection->outcome.alive.empty()
                                       ? nlohmann::json()
                                       : nlohmann::json(postselection->outcome.alive.front())},
                          {"means", means}};
  }
  if (testing)
    j["testing"] = {{"configurations", testing->ids},
                    {"instances", testing->instances},
                    {"seeds", testing->seeds},
                    {"costs", testing->costs}};
  if (mpi_per_rank)
    j["mpi"] = {{"ranks", mpi_per_rank->size()}, {"experiments_per_rank", *mpi_per_rank}};
  write_file_atomically(options_.summary, j.dump(2) + "\n");
}

}  // namespace automode::runner

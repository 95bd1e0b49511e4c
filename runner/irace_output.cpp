#include "runner/irace_output.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <ctime>

#include "race/expression.hpp"
#include "race/r_print.hpp"
#include "race/race.hpp"

namespace automode::runner {
namespace {

using race::LoopState;
using race::r_as_character;

void print(const std::string& text) {
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
}

// irace.note(): "# <local time with its zone>: " before the text.
std::string note(const std::string& text) {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S %Z", &local);
  return fmt::format("# {}: {}", stamp, text);
}

// R's cat() of a number: 7 significant digits.
std::string cat_number(double x) { return race::format_r_numbers({x}, 7).front(); }

const char* logical(bool b) { return b ? "TRUE" : "FALSE"; }

// irace's table of the race (race.R's table_hline and table_sprint).
std::string table_line(bool capping) {
  return capping ? "+-+-----------+--------+-----------+-----------+----------------+-----------+"
                   "--------+-----+----+------+\n"
                 : "+-+-----------+-----------+-----------+----------------+-----------+--------+"
                   "-----+----+------+\n";
}

std::string table_header(bool capping) {
  const std::string line = table_line(capping);
  return line +
         (capping ? "| |   Instance|   Bound|      Alive|       Best|       Mean best| Exp so "
                    "far|  W time|  rho|KenW|  Qvar|\n"
                  : "| |   Instance|      Alive|       Best|       Mean best| Exp so far|  W "
                    "time|  rho|KenW|  Qvar|\n") +
         line;
}

constexpr const char* kMarkers =
    "# Markers:\n"
    "     x No test is performed.\n"
    "     c Configurations are discarded only due to capping.\n"
    "     - The test is performed and some configurations are discarded.\n"
    "     = The test is performed but no configuration is discarded.\n"
    "     ! The test is performed and configurations could be discarded but elite "
    "configurations are preserved.\n"
    "     . All alive configurations are elite and nothing is discarded\n\n";

// R's sprintf("%#16.10g", x), NA printed as R prints it.
std::string performance(double x) {
  return std::isnan(x) ? fmt::format("{:>16}", "NA") : fmt::format("{:#16.10g}", x);
}

// What irace's catInfo() prints after its note (the loop's variables, with cat()).
std::string loop_variables(const LoopState& s) {
  return fmt::format(
      "# Iteration: {}\n# nbIterations: {}\n# experimentsUsedSoFar: {}\n# timeUsed: {}\n"
      "# remainingBudget: {}\n# currentBudget: {}\n# number of elites: {}\n"
      "# nbConfigurations: {}\n",
      s.iteration, s.n_iterations, s.experiments_used, cat_number(s.time_used), s.remaining,
      s.current_budget, s.elites, s.configurations);
}

// irace's words for why it stopped, by our stop reason (IteratedRaceResult::stop_reason);
// empty where irace prints nothing (the limit of iterations, below debugLevel 1).
std::string stopped_because(const std::string& reason, int min_survivors) {
  if (reason == "Budget exhausted") return "Stopped because budget is exhausted\n";
  if (reason == "Time budget exhausted") return "Stopped because time budget is exhausted\n";
  if (reason == "Not enough budget to enforce the value of nbConfigurations")
    return "Stopped because there is not enough budget to enforce the value of "
           "nbConfigurations.\n";
  if (reason == "Not enough budget to race more than the minimum configurations")
    return fmt::format(
        "Stopped because there is not enough budget left to race more than the minimum ({})\n"
        "# You may either increase the budget or set 'minNbSurvival' to a lower value\n",
        min_survivors);
  if (reason == "Not enough budget left to race newly sampled configurations")
    return "Stopped because there is not enough budget left to race newly sampled "
           "configurations\n";
  if (reason == "Not enough budget to race all configurations up to the first test (or mu)")
    return "Stopped because there is not enough budget left to race all configurations up to "
           "the first test (or mu)\n";
  return "";
}

bool by_ranks(const race::Scenario& scenario) {
  return race::parse_test_type(scenario.test_type) == race::TestType::kFriedman;
}

std::string elites_note(const race::Scenario& scenario) {
  return note(fmt::format(
      "Elite configurations (first number is the configuration ID; listed from best to worst "
      "according to the {}):\n",
      by_ranks(scenario) ? "sum of ranks" : "mean value"));
}

}  // namespace

IraceOutput::IraceOutput(const RaceSetup& setup)
    : setup_(setup),
      plan_(race::plan_race(setup.scenario, setup.space, setup.instances.size(), setup.options)) {}

void IraceOutput::preamble() const {
  const race::Scenario& scenario = setup_.scenario;
  if (scenario.quiet) return;
  std::string out;
  // irace 3.5's scenario check prints these two parameters' names and domains when capping is
  // on (a debugging print left in its checkScenario()).
  if (scenario.capping)
    out += "cappingType \nmedian,mean,worst,best \nboundType \ninstance,candidate \n";
  if (!scenario.configurations_file.empty())
    out += fmt::format("# Read {} configuration(s) from file '{}'\n", setup_.initial.size(),
                       scenario.configurations_file);
  print(out);
}

void IraceOutput::estimation(const race::TimeEstimation& e) const {
  const race::Scenario& scenario = setup_.scenario;
  if (scenario.quiet) return;
  print(note(fmt::format("Estimating execution time using {}% of {} = {}\n",
                         r_as_character(100 * scenario.budget_estimation), scenario.max_time,
                         e.estimation_time)) +
        note(fmt::format("Estimated execution time is {} based on {} configurations and {} "
                         "instances. Used time: {}, remaining time: {}, remaining budget "
                         "(experiments): {}\n",
                         r_as_character(e.bound_estimate), e.configurations, e.instances,
                         r_as_character(e.time_used),
                         r_as_character(static_cast<double>(scenario.max_time) - e.time_used),
                         e.remaining)));
}

void IraceOutput::loop(const LoopState& state) {
  const race::Scenario& scenario = setup_.scenario;
  if (scenario.quiet) return;
  std::string out;
  if (!initialized_) {
    initialized_ = true;
    std::string block = "Initialization\n";
    if (scenario.elitist)
      block += fmt::format("# Elitist race\n# Elitist new instances: {}\n# Elitist limit: {}\n",
                           scenario.elitist_new_instances, scenario.elitist_limit);
    else
      block += "# Non-elitist race\n";
    block += fmt::format(
        "# nbIterations: {}\n# minNbSurvival: {}\n# nbParameters: {}\n# seed: {}\n"
        "# confidence level: {}\n# budget: {}\n",
        state.n_iterations, plan_.min_survivors, plan_.dimension, setup_.options.seed,
        r_as_character(scenario.confidence), state.remaining);
    if (scenario.max_time > 0)
      block +=
          fmt::format("# time budget: {}\n",
                      r_as_character(static_cast<double>(scenario.max_time) - state.time_used));
    block +=
        fmt::format("# mu: {}\n# deterministic: {}\n", std::max(scenario.mu, scenario.first_test),
                    logical(scenario.deterministic));
    if (scenario.capping)
      block += fmt::format(
          "# capping: {}\n# type bound: {}\n# boundMax: {}\n# par bound: {}\n# bound digits: "
          "{}\n",
          scenario.capping_type, scenario.bound_type, scenario.bound_max, scenario.bound_par,
          scenario.bound_digits);
    else if (scenario.bound_max > 0)
      block += fmt::format("# boundMax: {}\n", scenario.bound_max);
    out += note(block + "\n");
  }
  switch (state.event) {
    case LoopState::Event::kStart: {
      std::string block = fmt::format("Iteration {} of {}\n# experimentsUsedSoFar: {}\n",
                                      state.iteration, state.n_iterations, state.experiments_used);
      if (scenario.max_time > 0)
        block += fmt::format("# timeUsed: {}\n# boundEstimate: {}\n",
                             r_as_character(state.time_used), r_as_character(state.bound_estimate));
      block += fmt::format("# remainingBudget: {}\n# currentBudget: {}\n# nbConfigurations: {}\n",
                           state.remaining, state.current_budget, state.configurations);
      out += note(block);
      if (state.preliminary_rows > 0)
        out += note(
            fmt::format("Preliminary execution of {} elite configuration(s) over {} instance(s).\n",
                        state.preliminary_elites, state.preliminary_rows));
      capping_ = scenario.capping;
      out += kMarkers + table_header(capping_);
      race_started_ = std::chrono::steady_clock::now();
      break;
    }
    case LoopState::Event::kSkip:
      out += note("Not enough budget for this iteration, skipping to the next one.\n") +
             loop_variables(state);
      break;
    case LoopState::Event::kStop: {
      const std::string because = stopped_because(state.stop_reason, plan_.min_survivors);
      if (!because.empty()) out += note(because) + loop_variables(state);
      break;
    }
  }
  print(out);
}

void IraceOutput::step(const race::RaceStep& step) const {
  if (setup_.scenario.quiet) return;
  // The wall-clock time since the race started, as %H:%M:%S.
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(
                           std::chrono::steady_clock::now() - race_started_)
                           .count();
  const std::string elapsed =
      fmt::format("{:02}:{:02}:{:02}", (seconds / 3600) % 24, (seconds / 60) % 60, seconds % 60);
  std::string out = fmt::format("|{}|{:>11}|", step.marker, step.pair + 1);
  if (capping_)
    out += std::isnan(step.bound) ? std::string("      NA|") : fmt::format("{:8.2f}|", step.bound);
  out += fmt::format("{:>11}|{:>11}|{}|{:>11}|{}", step.alive, step.best_id,
                     performance(step.best_mean), step.experiments, elapsed);
  out += std::isnan(step.kendall_w)
             ? std::string("|   NA|  NA|    NA|\n")
             : fmt::format("|{:+4.2f}|{:.2f}|{:.4f}|\n", step.rho, step.kendall_w, step.qvar);
  print(out);
}

// race.R's race.print.footer: the table's last line, the race's best and its mean, and the
// best with its .ID. and .PARENT.
std::string IraceOutput::footer(const race::IteratedRaceResult& result, int best_id,
                                double best_mean) const {
  std::string out = table_line(capping_);
  if (best_id <= 0) return out;
  const race::Candidate& best = result.configurations[static_cast<std::size_t>(best_id - 1)];
  const std::vector<int> parents{best.parent};
  out += fmt::format(
      "Best-so-far configuration: {:>11}    mean value: {}\nDescription of the best-so-far "
      "configuration:\n",
      best.id, performance(best_mean));
  return out +
         race::configurations_table(setup_.space, {best.id}, {best.configuration}, 9999, &parents) +
         "\n";
}

void IraceOutput::race_end(const race::IteratedRaceResult& so_far) const {
  const race::Scenario& scenario = setup_.scenario;
  if (scenario.quiet || so_far.iterations.empty()) return;
  const race::IterationRecord& record = so_far.iterations.back();
  std::string out =
      footer(so_far, record.elites.empty() ? 0 : record.elites.front(), record.race_best_mean);
  out += elites_note(scenario);
  std::vector<race::Configuration> elites;
  for (int id : record.elites)
    elites.push_back(so_far.configurations[static_cast<std::size_t>(id - 1)].configuration);
  if (!elites.empty()) out += race::configurations_table(setup_.space, record.elites, elites, 9999);
  print(out);
}

void IraceOutput::postselection_start(const race::IteratedRaceResult& result, std::int64_t budget) {
  const race::Scenario& scenario = setup_.scenario;
  if (scenario.quiet) return;
  race::PostselectionResult settings;
  settings.candidates = race::postselection_candidates(result);
  settings.budget = budget;
  // psRace reads irace's log file, names it, and races without capping.
  const std::string header = race::postselection_header(settings, scenario, scenario.log_file);
  capping_ = false;
  print(note(header.substr(2)) + kMarkers + table_header(capping_));
  race_started_ = std::chrono::steady_clock::now();
}

void IraceOutput::postselection_step(const race::RaceStep& step) const { this->step(step); }

void IraceOutput::postselection_end(const race::PostselectionResult& ps,
                                    const race::IteratedRaceResult& result) const {
  const race::Scenario& scenario = setup_.scenario;
  if (scenario.quiet) return;
  const std::string elites = race::postselection_elites(ps, scenario, setup_.space, result);
  print(footer(result, ps.outcome.alive.empty() ? 0 : ps.outcome.alive.front(),
               ps.outcome.best_mean) +
        note(elites.substr(2)));
}

void IraceOutput::total_time() const {
  if (setup_.scenario.quiet) return;
  // irace's Timer: the process's and its children's CPU times, as R's proc.time() (ms).
  rusage self{}, children{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &children);
  const auto seconds = [](const timeval& a, const timeval& b) {
    return std::round((static_cast<double>(a.tv_sec + b.tv_sec) +
                       static_cast<double>(a.tv_usec + b.tv_usec) * 1e-6) *
                      1000.0) /
           1000.0;
  };
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  print(fmt::format("# Total CPU user time: {}, CPU sys time: {}, Wall-clock time: {}\n",
                    cat_number(seconds(self.ru_utime, children.ru_utime)),
                    cat_number(seconds(self.ru_stime, children.ru_stime)),
                    cat_number(std::round(wall * 1000.0) / 1000.0)));
}

void IraceOutput::testing(const std::string* report) const {
  const race::Scenario& scenario = setup_.scenario;
  if (scenario.quiet) return;
  // irace tests from its log file: without one it says so and tests nothing.
  if (scenario.log_file.empty()) {
    print(
        note("No logFile provided to perform the testing of configurations. Skipping "
             "testing.\n"));
    return;
  }
  if (report) {
    // The lines irace prints with irace.note() carry its date.
    std::string out;
    std::size_t from = 0;
    while (from < report->size()) {
      std::size_t end = report->find('\n', from);
      end = end == std::string::npos ? report->size() : end + 1;
      const std::string line = report->substr(from, end - from);
      const bool noted = line.rfind("# Testing configurations (", 0) == 0 ||
                         line.rfind("# Testing results (", 0) == 0 ||
                         line.rfind("# Finished testing", 0) == 0;
      out += noted ? note(line.substr(2)) : line;
      from = end;
    }
    print(out);
    return;
  }
  print(fmt::format(
            "\n\n# Testing of elite configurations: {} \n# Testing iteration configurations: {} "
            "\n",
            scenario.test_nb_elites, logical(scenario.test_iteration_elites)) +
        (scenario.test_nb_elites > 0 ? note("No test instances, skip testing\n") : ""));
}

}  // namespace automode::runner

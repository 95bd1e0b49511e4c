#include "runner/race_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>

#include "race/error.hpp"
#include "race/iterated_race.hpp"
#include "race/parameters.hpp"
#include "race/scenario.hpp"
#include "runner/builtin_evaluator.hpp"
#include "runner/numbers.hpp"

#if __has_include("race/process_evaluator.hpp")
#include "race/process_evaluator.hpp"
#define AUTOMODE_HAS_PROCESS_EVALUATOR 1
#endif

namespace automode::runner {
namespace {

constexpr const char* kHelp =
    "Usage: automode race --scenario FILE [options] [irace options]\n"
    "\n"
    "Tunes the parameters of an irace 3.5 scenario with irace's iterated race, or with\n"
    "AutoMoDe-Vanilla's F-Race (one race of B/6 uniformly sampled candidates).\n"
    "Prints the plan and a progress line per race step on stderr, and irace's\n"
    "\"# Best configurations as commandlines\" on stdout.\n"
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
    "\n"
    "irace options override the scenario file, with irace's names: --max-experiments N,\n"
    "--parallel N, --seed S, --first-test N, --each-test N, --confidence X, --iterations N,\n"
    "--min-survival N, --num-configurations N, --elitist 0|1, --test-type T, --digits N, ...\n"
    "(--opt value or --opt=value).\n";

// Writes `content` to `path` through a temporary file, so no half-written file is left.
void write_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw race::RaceError(fmt::format("{}: cannot write file", path));
    out << content;
    if (!out.flush()) throw race::RaceError(fmt::format("{}: cannot write file", path));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw race::RaceError(fmt::format("{}: cannot write file ({})", path, ec.message()));
}

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  if (seconds < 60) return fmt::format("{:.1f}s", seconds);
  if (seconds < 3600) return fmt::format("{}m{:02}s", static_cast<int>(seconds) / 60,
                                         static_cast<int>(seconds) % 60);
  return fmt::format("{}h{:02}m", static_cast<int>(seconds) / 3600,
                     (static_cast<int>(seconds) % 3600) / 60);
}

struct Options {
  std::string scenario, mode, evaluator, summary;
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

std::string extra(const race::Scenario& s, const std::string& name) {
  auto it = s.extras.find(name);
  return it == s.extras.end() ? std::string() : it->second;
}

}  // namespace

int cmd_race(const std::vector<std::string>& args) {
  const Options o = parse_options(args);
  if (o.help) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (o.scenario.empty()) throw race::RaceError("race: missing --scenario FILE");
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
  options.seed = scenario.seed ? static_cast<std::uint64_t>(*scenario.seed)
                               : static_cast<std::uint64_t>(std::random_device{}() & 0x7fffffff);

  std::unique_ptr<race::Evaluator> evaluator;
  const int threads = std::max(1, scenario.parallel);
  if (evaluator_name == "builtin") {
    evaluator = std::make_unique<BuiltinEvaluator>(threads);
  } else {
#ifdef AUTOMODE_HAS_PROCESS_EVALUATOR
    evaluator = std::make_unique<race::ProcessEvaluator>(race::process_options(scenario));
#else
    throw race::RaceError("race: process evaluator not available yet (use --evaluator builtin)");
#endif
  }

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
  if (o.verbose)
    std::fputs("# iteration step marker  alive  best  best-mean  experiments  elapsed\n", stderr);

  auto on_step = [&](const race::RaceProgress& p) {
    const double eta = p.used > 0 ? p.elapsed * static_cast<double>(p.budget - p.used) /
                                        static_cast<double>(p.used)
                                  : NAN;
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
  const race::IteratedRaceResult result = race::iterated_race(
      scenario, space, forbidden, initial, instances, *evaluator, options, on_step);

  std::fputs(fmt::format("# Stop: {}\n# Experiments used: {} of {}\n", result.stop_reason,
                         result.experiments, plan.budget)
                 .c_str(),
             stderr);
  if (result.elite_ids.empty())
    throw race::RaceError(fmt::format("race: no configuration survived ({})", result.stop_reason));
  std::size_t width = 0;
  for (int id : result.elite_ids) width = std::max(width, std::to_string(id).size());
  std::string out = "# Best configurations as commandlines (first number is the configuration ID)\n";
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
    write_atomically(o.summary, j.dump(2) + "\n");
  }
  return 0;
}

}  // namespace automode::runner

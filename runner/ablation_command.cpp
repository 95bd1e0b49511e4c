#include "runner/ablation_command.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <sstream>

#include "base/files.hpp"
#include "race/ablation.hpp"
#include "race/error.hpp"
#include "race/irace_log.hpp"
#include "race/r_print.hpp"
#include "runner/cli_support.hpp"
#include "runner/console.hpp"
#include "runner/log.hpp"
#include "runner/numbers.hpp"
#include "runner/race_setup.hpp"
#include "runner/stop_signals.hpp"
#include "sim/error.hpp"

namespace automode::runner {

namespace {

void print(const std::string& text) {
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
}

// The configurations as irace prints them, row names their IDs.
std::string table(const race::ParameterSpace& space, const std::vector<race::Candidate>& all) {
  std::vector<int> ids;
  std::vector<race::Configuration> configurations;
  for (const race::Candidate& c : all) {
    ids.push_back(c.id);
    configurations.push_back(c.configuration);
  }
  return race::configurations_table(space, ids, configurations, 9999);
}

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) {
    const std::size_t a = name.find_first_not_of(" \t"), b = name.find_last_not_of(" \t");
    if (a == std::string::npos) throw Error("ablation: --params: an empty parameter name");
    out.push_back(name.substr(a, b - a + 1));
    if (std::find(out.begin(), out.end() - 1, out.back()) != out.end() - 1)
      throw Error(fmt::format("ablation: --params: {} is named twice", out.back()));
  }
  if (out.empty() || text.back() == ',') throw Error("ablation: --params: an empty parameter name");
  return out;
}

}  // namespace

int cmd_ablation(const std::vector<std::string>& args) {
  CLI::App app(
      "Ablation between two configurations of an irace log (docs/ablation.md), as irace 3.5's "
      "ablation(): from the source, change one parameter at a time to the target's value, race "
      "the changes, keep the best, until the target is reached. Reads irace.Rdata as written by "
      "`automode race` or by R irace; writes the ablation log R's plotAblation() reads.",
      "automode ablation");
  std::string log_file, src_text = "1", target_text, params_text, type = "full",
                        n_instances_text = "1", seed_text = "1234567",
                        output = "log-ablation.Rdata", exec_dir, parallel_text;
  app.add_option("-l,--log-file", log_file, "the irace log (irace.Rdata)")
      ->required()
      ->check(path_value());
  app.add_option("-S,--src", src_text, "the source configuration's ID (default 1)");
  app.add_option("-T,--target", target_text,
                 "the target configuration's ID (default: the last iteration's best)");
  app.add_option("-P,--params", params_text,
                 "the parameters to change, separated by commas (default: all)");
  app.add_option("-t,--type", type,
                 "full: every configuration on every instance; racing: race them (default full)");
  app.add_option("-n,--n-instances", n_instances_text,
                 "full: n-instances * firstTest instances (default 1)");
  app.add_option("--seed", seed_text, "the ablation's seed (default 1234567, as irace)");
  app.add_option("-o,--output-file", output,
                 "the ablation log to write (default log-ablation.Rdata; \"\" writes none)");
  app.add_option("-e,--exec-dir", exec_dir, "where the target-runner runs (default the log's)")
      ->check(path_value());
  app.add_option("--parallel", parallel_text, "target-runner calls at once (default the log's)");
  // Refused by name, with or without a value.
  for (const char* refused :
       {"-p,--plot", "-O,--plot-type", "--old-path", "--new-path", "-s,--scenario"})
    app.add_option(refused, "not supported (see docs/ablation.md)")->expected(0, 1);
  app.footer(
      "Example:\n"
      "  automode ablation --log-file irace.Rdata --src 1 --target 27\n"
      "  Rscript -e 'irace::plotAblation(\"log-ablation.Rdata\", pdf.file = \"ablation.pdf\")'\n");
  if (!parse_cli(app, args)) return 0;
  for (const char* plot : {"--plot", "--plot-type"})
    if (app.count(plot) > 0)
      throw Error(fmt::format(
          "ablation: {}: draw the ablation log with R: irace::plotAblation(\"{}\", pdf.file = "
          "\"ablation.pdf\")",
          plot, output));
  if (app.count("--old-path") + app.count("--new-path") > 0)
    throw Error(
        "ablation: --old-path/--new-path are not supported: give --exec-dir, or move "
        "the files back where the log names them");
  if (app.count("--scenario") > 0)
    throw Error(
        "ablation: --scenario is not supported: the log's scenario is used "
        "(--exec-dir and --parallel override it)");
  race::AblationOptions options;
  options.src = parse_count(src_text, "ablation: --src", 1 << 30);
  if (app.count("--target") > 0)
    options.target = parse_count(target_text, "ablation: --target", 1 << 30);
  if (app.count("--params") > 0) options.parameters = split_names(params_text);
  if (type == "full") {
    options.type = race::AblationOptions::Type::kFull;
  } else if (type == "racing") {
    options.type = race::AblationOptions::Type::kRacing;
  } else {
    throw Error(fmt::format("ablation: --type must be full or racing, not \"{}\"", type));
  }
  options.n_instances = parse_count(n_instances_text, "ablation: --n-instances", 1 << 20);
  options.seed = parse_seed(seed_text, "ablation: --seed");
  refuse_same_files("ablation", {{"--output-file", output}}, {{"--log-file", log_file}});
  if (!output.empty())
    if (const std::string problem = base::check_writable(output); !problem.empty())
      throw Error(fmt::format("ablation: --output-file {}: {}", output, problem));

  race::IraceLog log = race::read_irace_log(log_file);
  try {
    if (!exec_dir.empty()) race::apply_override(log.scenario, "--exec-dir", exec_dir);
    if (!parallel_text.empty()) race::apply_override(log.scenario, "--parallel", parallel_text);
    log.scenario.validate();
  } catch (const race::RaceError& e) {
    throw race::RaceError(fmt::format("ablation: the scenario of {}: {}", log_file, e.what()));
  }
  RaceSetup setup;
  setup.scenario = log.scenario;
  setup.space = log.space;
  setup.evaluator_name = "process";
  setup.instances = log.instances;
  StopSignals stop_signals;
  RaceEvaluators evaluators = make_race_evaluators(setup);

  const race::AblationInput input{&log.scenario, &log.space, &log.instances, &log.configurations,
                                  &log.iteration_elites};
  race::AblationReport report;
  const std::string kind = options.type == race::AblationOptions::Type::kFull ? "full" : "racing";
  std::size_t pairs = 0;
  report.started = [&](const race::AblationResult& r) {
    pairs = r.pairs.size();
    print(fmt::format("# Starting ablation from {} to {}\n# Seed: {}\n", r.source_id, r.target_id,
                      options.seed));
    for (const auto& [what, id] : {std::pair<const char*, int>{"Source", r.source_id},
                                   std::pair<const char*, int>{"Target", r.target_id}})
      for (const race::Candidate& c : log.configurations)
        if (c.id == id)
          print(fmt::format("# {} configuration (row number is ID):\n{}", what,
                            table(log.space, {c})));
    print(
        fmt::format("# Executing source and target configurations on the given instances "
                    "({})...\n",
                    r.pairs.size()));
  };
  report.generated = [&](const race::AblationStep& step) {
    print(fmt::format("# Generating configurations (row number is ID): {}\n{}",
                      fmt::join(step.parameters, " "), table(log.space, step.candidates)));
    print(fmt::format("# Ablation ({}) of {} configurations on {} instances.\n", kind,
                      step.candidates.size(), pairs));
  };
  report.race_step = [&](const race::RaceStep& s) {
    log_info(fmt::format("ablation: race step {}, {} alive, best {} (mean {})", s.step, s.alive,
                         s.best_id, human_number(s.best_mean)));
  };
  report.chosen = [&](const race::AblationStep& step, const race::Candidate& from) {
    std::string text = "# Best changed parameters:\n";
    const race::Candidate& to = step.candidates[step.best];
    for (const std::string& name : step.changed[step.best]) {
      const std::size_t p = *log.space.find(name);
      text += fmt::format("# {} : {} -> {}\n", name, log.space.format_value(from.configuration, p),
                          log.space.format_value(to.configuration, p));
    }
    print(text);
  };
  // The ablation log's scenario keeps the log's seed, as irace's does.
  const std::uint64_t log_seed =
      log.scenario.seed ? static_cast<std::uint64_t>(*log.scenario.seed) : options.seed;
  // The ablation log is rewritten as the ablation goes (complete = FALSE), as irace does.
  report.progressed = [&](const race::AblationResult& so_far) {
    if (!output.empty())
      write_file_atomically(output, race::ablation_log_file(so_far, input, log_seed, false));
  };
  race::AblationResult result;
  try {
    result = race::run_ablation(input, options, evaluators.used(), report);
  } catch (const std::exception& error) {
    if (!StopSignals::stop_flag().load()) throw;
    const int signal = StopSignals::received();
    Console::err().end_progress();
    log_error(fmt::format("automode ablation: {} received: interrupted ({}){}",
                          StopSignals::name(signal), error.what(),
                          output.empty()
                              ? std::string()
                              : "; the ablation so far is in " + output + " (complete = FALSE)"));
    return StopSignals::exit_status(signal);
  }
  Console::err().end_progress();
  if (result.stopped_early) print("# Stopping ablation, no parameter change possible.\n");
  for (const race::Candidate& c : result.configurations)
    if (c.id == result.best_id) print("# Final best configuration:\n" + table(log.space, {c}));
  std::string path;
  for (int id : result.trajectory) path += (path.empty() ? "" : " -> ") + std::to_string(id);
  print("# Trajectory (configuration IDs): " + path + "\n");
  if (!output.empty()) {
    write_file_atomically(output, race::ablation_log_file(result, input, log_seed));
    log_info(fmt::format("ablation: wrote {}", output));
  }
  return 0;
}

}  // namespace automode::runner

// automode: the command-line tool. Every error is one line on stderr and exit status 1.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "base/files.hpp"
#include "fsm/dot.hpp"
#include "grammar/codec.hpp"
#include "grammar/irace_parameters.hpp"
#include "runner/ablation_command.hpp"
#include "runner/builtin_evaluator.hpp"
#include "runner/cli_support.hpp"
#include "runner/evaluate.hpp"
#include "runner/evostick_command.hpp"
#include "runner/log.hpp"
#include "runner/numbers.hpp"
#include "runner/probes.hpp"
#include "runner/race_command.hpp"
#include "runner/svg.hpp"
#include "runner/version.hpp"
#include "runner/view_command.hpp"
#include "sim/error.hpp"

#ifndef AUTOMODE_VERSION
#define AUTOMODE_VERSION "unknown"
#endif

namespace automode::runner {
namespace {

using Args = std::vector<std::string>;

// The line each --help prints about the numbers it reads.
#define AUTOMODE_OUR_NUMBERS                                                          \
  "Numbers follow automode's strict decimal grammar (no +1, 01, .5, 1., 0x10, Inf): " \
  "docs/numbers.md\n"

constexpr const char* kUsage =
    "automode " AUTOMODE_VERSION
    ": automatic modular design of robot-swarm control software (AutoMoDe-Vanilla)\n"
    "\n"
    "Usage: automode <command> [options]\n"
    "\n"
    "Commands:\n"
    "  run            simulate a PFSM on a mission and print its score\n"
    "  target-runner  irace's target-runner protocol: ID IID SEED INSTANCE [BOUND] PFSM...\n"
    "  dot            print a PFSM as Graphviz DOT, or draw it as SVG (--svg FILE)\n"
    "  grammar        print the irace parameter file of the PFSM space\n"
    "  bench          time whole runs of the reference PFSMs\n"
    "  race           tune an irace scenario: iterated race or F-Race (--scenario FILE)\n"
    "  ablation       irace's ablation between two configurations of an irace log\n"
    "  evostick       EvoStick, the neuro-evolution baseline: design, run, target-runner, ...\n"
    "  view           write one HTML page that plays a run back in the browser\n"
    "\n"
    "Run 'automode <command> --help' for the options of a command; 'automode --version'\n"
    "(or -v, as in irace) prints the version; docs/flags.md lists every flag of every command.\n"
    "Messages on stderr: AUTOMODE_LOG_LEVEL=error|warn|info|debug|trace (default info), or\n"
    "--log-level on race and evostick design: docs/outputs.md, Log levels.\n"
    "Numbers: automode's flags and PFSMs strict decimal, what irace reads R's: docs/numbers.md\n";

struct Summary {
  double mean, sd, min, median, max;
};

Summary summarise(std::vector<double> v) {
  Summary s{};
  const double n = static_cast<double>(v.size());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  const std::size_t m = v.size() / 2;
  s.median = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  return s;
}

std::string trace_csv(const std::vector<std::vector<sim::Pose>>& trace) {
  std::string out = "step,robot,x,y,theta\n";
  for (std::size_t t = 0; t < trace.size(); ++t) {
    for (std::size_t i = 0; i < trace[t].size(); ++i) {
      const sim::Pose& p = trace[t][i];
      out += fmt::format("{},{},{},{},{}\n", t, i, p.x, p.y, p.theta);
    }
  }
  return out;
}

int cmd_run(const Args& all) {
  auto [args, tokens] = split_fsm(all);
  CLI::App app(
      "Simulates a PFSM on a mission and prints \"Score <value>\". Everything after "
      "--fsm-config is the PFSM (the AutoMoDe string).",
      "automode run");
  std::string mission_path, model_path, trace_path, probes_path, seed_text, runs_text = "1";
  std::string sensing = "on-demand";
  bool quiet = false;
  app.add_option("--mission", mission_path, "mission file (TOML)")->required()->check(path_value());
  app.add_option("--model", model_path, "robot model file (default: the reference model)")
      ->check(path_value());
  app.add_option("--seed", seed_text, "seed, an integer in [0, 2^32)")->required();
  app.add_option("--runs", runs_text, "run seeds S..S+K-1 and print a summary on stderr");
  app.add_option("--trace", trace_path,
                 "write the run's trace (one run only): FILE.json everything `automode view` "
                 "shows (docs/trace.md), any other name the poses of every step as CSV")
      ->check(path_value());
  app.add_option("--probes", probes_path,
                 "write per-step probes (states, spots, pushed stopped robots, messages, "
                 "contacts) as CSV, docs/fidelity.md (one run only)")
      ->check(path_value());
  app.add_flag("--quiet", quiet, "print bare numbers");
  app.add_option("--sensing", sensing,
                 "on-demand (default: only the sensors the current state reads) or eager "
                 "(every sensor every step); both give the same run")
      ->check(CLI::IsMember({"on-demand", "eager"}));
  app.footer(
      "Example: automode run --mission irace_scenarios/missions/aggregation.toml "
      "--seed 1 --fsm-config --nstates 1 --s0 0 --rwm0 50\n" AUTOMODE_OUR_NUMBERS);
  if (!parse_cli(app, args)) return 0;
  if (std::find(all.begin(), all.end(), "--fsm-config") == all.end())
    throw Error("run: missing --fsm-config followed by the PFSM");
  if (tokens.empty()) throw Error("run: no PFSM after --fsm-config");
  const auto [seed, runs] = parse_seed_runs(seed_text, runs_text);
  if (!trace_path.empty() && runs != 1) throw Error("--trace: needs a single run (--runs 1)");
  if (!probes_path.empty() && runs != 1) throw Error("--probes: needs a single run (--runs 1)");
  if (!probes_path.empty() && !trace_path.empty())
    throw Error("--probes: give --trace and --probes in separate runs");
  refuse_same_files("run", {{"--trace", trace_path}, {"--probes", probes_path}},
                    {{"--mission", mission_path}, model_input(model_path)});

  if (is_json_path(trace_path)) {
    const double score = write_pfsm_trace(tokens, mission_path, model_path, seed, trace_path);
    print_score(score, quiet);
    return 0;
  }
  const fsm::Spec spec = grammar::parse(tokens);
  const sim::Mission mission = sim::load_mission(mission_path);
  const sim::Model model = load_model_or_reference(model_path);
  if (!probes_path.empty()) {
    const ProbedRun r = probe_run(spec, mission, model, seed);
    write_file_atomically(probes_path, r.csv);
    print_score(r.score, quiet);
    return 0;
  }
  std::vector<double> scores;
  for (int k = 0; k < runs; ++k) {
    sim::RunOptions options;
    options.trace = !trace_path.empty();
    options.sensing = sensing == "eager" ? sim::Sensing::kEager : sim::Sensing::kOnDemand;
    const sim::RunResult r =
        evaluate(spec, mission, model, seed + static_cast<std::uint32_t>(k), options);
    if (options.trace) write_file_atomically(trace_path, trace_csv(r.trace));
    scores.push_back(r.score);
    print_score(r.score, quiet);
  }
  if (runs > 1) log_info(summary_line(scores));
  return 0;
}

int cmd_target_runner(const Args& all) {
  if (!all.empty() && (all[0] == "--help" || all[0] == "-h")) {
    std::fputs(
        "Usage: automode target-runner [--time] ID IID SEED INSTANCE [BOUND] PFSM-TOKENS...\n"
        "irace's target-runner protocol: simulates the PFSM on the mission file INSTANCE with\n"
        "SEED and prints the negated score (irace minimises) as the only output. BOUND is\n"
        "irace's boundMax, present when the fifth argument is a bare number; it is ignored.\n"
        "--time: print \"cost time\", time the CPU seconds of the simulation, as a scenario\n"
        "with maxTime needs (the scenarios' target-runner-time wrappers pass it).\n"
        "On error: one line on stderr, exit status 1.\n"
        "Numbers: SEED and the PFSM our strict decimal grammar, BOUND R's: docs/numbers.md\n",
        stdout);
    return 0;
  }
  const bool print_time = !all.empty() && all[0] == "--time";
  const Args args(all.begin() + (print_time ? 1 : 0), all.end());
  if (args.size() < 5)
    throw Error(
        fmt::format("target-runner: expected ID IID SEED INSTANCE [BOUND] PFSM..., got {} "
                    "argument{}",
                    args.size(), args.size() == 1 ? "" : "s"));
  const std::uint32_t seed = parse_seed(args[2], "target-runner: SEED");
  const std::string& instance = args[3];
  std::size_t first = 4;
  if (is_bare_number(args[4])) ++first;
  const Args tokens(args.begin() + static_cast<std::ptrdiff_t>(first), args.end());
  if (tokens.empty()) throw Error("target-runner: no PFSM tokens");
  const fsm::Spec spec = grammar::parse(tokens);
  const sim::Mission mission = sim::load_mission(instance);
  const sim::Model model = sim::reference_model();
  const double started = thread_cpu_seconds();
  const double score = evaluate(spec, mission, model, seed).score;
  if (print_time)
    std::fputs(
        fmt::format("{} {}\n", format_number(-score), format_number(thread_cpu_seconds() - started))
            .c_str(),
        stdout);
  else
    std::fputs((format_number(-score) + "\n").c_str(), stdout);
  return 0;
}

int cmd_dot(const Args& all) {
  // The short form: `automode dot [--fsm-config] PFSM...` prints DOT. Once an option is given,
  // --fsm-config is required and ends the options, as in `run`.
  const bool short_form =
      all.empty() || all[0] == "--fsm-config" ||
      (all[0] != "--svg" && all[0] != "--help" && all[0] != "-h" && all[0].rfind("--svg=", 0) != 0);
  if (short_form) {
    Args tokens = all;
    if (!tokens.empty() && tokens[0] == "--fsm-config") tokens.erase(tokens.begin());
    if (tokens.empty()) throw Error("dot: no PFSM tokens");
    std::fputs(fsm::to_dot(grammar::parse(tokens)).c_str(), stdout);
    return 0;
  }
  auto [args, tokens] = split_fsm(all);
  const bool help = std::find(args.begin(), args.end(), "--help") != args.end() ||
                    std::find(args.begin(), args.end(), "-h") != args.end();
  if (!help && args.size() == all.size())
    throw Error("dot: missing --fsm-config followed by the PFSM (it ends the options)");
  CLI::App app(
      "Prints a PFSM as Graphviz DOT, or draws it as SVG through Graphviz's dot with the "
      "viewer's behaviour colours (docs/trace.md).",
      "automode dot");
  std::string svg_path;
  app.add_option("--svg", svg_path, "write the drawing as SVG to this file")->check(path_value());
  app.footer(
      "Usage: automode dot [--fsm-config] PFSM-TOKENS...   (DOT on stdout)\n"
      "       automode dot --svg FILE --fsm-config PFSM-TOKENS...\n" AUTOMODE_OUR_NUMBERS);
  if (!parse_cli(app, args)) return 0;
  if (tokens.empty()) throw Error("dot: no PFSM after --fsm-config");
  const std::string dot = fsm::to_dot(grammar::parse(tokens));
  write_file_atomically(svg_path, dot_to_svg(dot));
  return 0;
}

int cmd_grammar(const Args& args) {
  CLI::App app(
      "Prints the irace parameter file of the PFSM space (grammar/vanilla.txt is "
      "--states 4 --transitions 4).",
      "automode grammar");
  std::string states_text = "4", transitions_text = "4", output;
  app.add_option("--states", states_text, "maximum number of states, 1..4");
  app.add_option("--transitions", transitions_text, "maximum outgoing transitions per state, 1..4");
  app.add_option("--output", output, "write to this file instead of stdout")->check(path_value());
  app.footer(AUTOMODE_OUR_NUMBERS);
  if (!parse_cli(app, args)) return 0;
  const int states = parse_count(states_text, "--states", 4);
  const int transitions = parse_count(transitions_text, "--transitions", 4);
  const std::string text = grammar::irace_parameters(states, transitions);
  if (output.empty()) {
    std::fputs(text.c_str(), stdout);
  } else {
    write_file_atomically(output, text);
  }
  return 0;
}

int cmd_bench(const Args& args) {
  CLI::App app(
      "Times whole 250-s runs of the reference PFSMs PA1 (aggregation) and PF1 "
      "(foraging), single thread.",
      "automode bench");
  std::string runs_text = "20";
  std::string missions_dir = base::data_dir() + "/irace_scenarios/missions";
  std::string model_path;
  app.add_option("--runs", runs_text, "runs per PFSM, 1..100000");
  app.add_option("--missions", missions_dir, "folder with aggregation.toml and foraging.toml")
      ->check(path_value());
  app.add_option("--model", model_path, "robot model file (default: the reference model)")
      ->check(path_value());
  app.footer(AUTOMODE_OUR_NUMBERS);
  if (!parse_cli(app, args)) return 0;
  const int runs = parse_count(runs_text, "--runs", 100000);
  const sim::Model model = load_model_or_reference(model_path);
  struct Case {
    const char* name;
    const char* mission;
    const char* pfsm;
  };
  const Case cases[] = {
      {"PA1", "aggregation",
       "--nstates 2 --s0 4 --att0 3 --n0 1 --n0x0 0 --c0x0 0 --p0x0 1 --s1 1 --n1 1 --n1x0 0 "
       "--c1x0 5 --p1x0 0.25"},
      {"PF1", "foraging",
       "--nstates 2 --s0 0 --rwm0 50 --n0 1 --n0x0 0 --c0x0 0 --p0x0 1 --s1 2 --n1 1 --n1x0 0 "
       "--c1x0 2 --p1x0 1"},
  };
  // The CSV is printed whole at the end: a bad mission or model (or a run that cannot start)
  // leaves no half of it on stdout.
  std::vector<sim::Mission> missions;
  for (const Case& c : cases)
    missions.push_back(sim::load_mission(missions_dir + "/" + c.mission + ".toml"));
  std::string csv =
      "pfsm,mission,runs,median_ms,mean_ms,physics_pct,neighbours_pct,proximity_pct,"
      "light_pct,ground_pct,messages_pct,controllers_pct,wheels_pct,mean_score\n";
  for (std::size_t m = 0; m < std::size(cases); ++m) {
    const Case& c = cases[m];
    const sim::Mission& mission = missions[m];
    const fsm::Spec spec = grammar::parse(std::string_view(c.pfsm));
    std::vector<double> ms, scores;
    sim::Profile total;
    for (int k = 0; k < runs; ++k) {
      sim::RunOptions options;
      options.profile = k % 2 == 1;  // profile every other run; time the others clean
      const auto t0 = std::chrono::steady_clock::now();
      const sim::RunResult r =
          evaluate(spec, mission, model, static_cast<std::uint32_t>(k + 1), options);
      const auto t1 = std::chrono::steady_clock::now();
      if (options.profile) {
        total += r.profile;
      } else {
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      }
      scores.push_back(r.score);
    }
    if (ms.empty()) ms.push_back(0.0);
    const Summary s = summarise(ms);
    const double parts = static_cast<double>(total.total().count());
    // With --runs 1 no run is profiled: its shares are NA, not 0.
    auto pct = [&](std::chrono::nanoseconds v) {
      return parts > 0 ? fmt::format("{:.1f}", 100.0 * static_cast<double>(v.count()) / parts)
                       : std::string("NA");
    };
    csv += fmt::format("{},{},{},{:.3f},{:.3f},{},{},{},{},{},{},{},{},{}\n", c.name, c.mission,
                       runs, s.median, s.mean, pct(total.physics), pct(total.neighbours),
                       pct(total.proximity), pct(total.light), pct(total.ground),
                       pct(total.messages), pct(total.controllers), pct(total.wheels),
                       format_number(summarise(scores).mean));
  }
  std::fputs(csv.c_str(), stdout);
  return 0;
}

int dispatch(const Args& args) {
  if (args.empty()) {
    log_error(kUsage);  // no command: an error, with the usage
    return 1;
  }
  const std::string& cmd = args[0];
  const Args rest(args.begin() + 1, args.end());
  // `automode help run` is `automode run --help`, as git's and cargo's help.
  if (cmd == "help" && !rest.empty()) {
    if (rest[0].starts_with("-"))
      throw Error(fmt::format("help: {} is not a command (automode help run)", rest[0]));
    if (rest.size() > (rest[0] == "evostick" ? 2u : 1u))
      throw Error("help: give one command (automode help run, automode help evostick design)");
    if (rest[0] == "help") return dispatch({"help"});
    Args asked = rest;
    asked.push_back("--help");
    return dispatch(asked);
  }
  if (cmd == "--help" || cmd == "-h" || cmd == "help" || cmd == "--version" || cmd == "-v") {
    if (!rest.empty()) throw Error(fmt::format("{} takes no arguments, not \"{}\"", cmd, rest[0]));
    std::fputs(cmd == "--version" || cmd == "-v" ? version_line().c_str() : kUsage, stdout);
    return 0;
  }
  if (cmd == "run") return cmd_run(rest);
  if (cmd == "target-runner") return cmd_target_runner(rest);
  if (cmd == "dot") return cmd_dot(rest);
  if (cmd == "grammar") return cmd_grammar(rest);
  if (cmd == "bench") return cmd_bench(rest);
  if (cmd == "race") return cmd_race(rest);
  if (cmd == "ablation") return cmd_ablation(rest);
  if (cmd == "evostick") return cmd_evostick(rest);
  if (cmd == "view") return cmd_view(rest);
  throw Error(fmt::format("unknown command \"{}\" (try automode --help)", cmd));
}

}  // namespace
}  // namespace automode::runner

int main(int argc, char** argv) {
  try {
    automode::runner::init_log();
    return automode::runner::dispatch(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::exception& e) {
    automode::runner::log_failure(e);
  }
  return 1;
}

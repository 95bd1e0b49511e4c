#include "runner/view_command.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <system_error>

#include "base/files.hpp"
#include "evostick/genome.hpp"
#include "grammar/codec.hpp"
#include "runner/cli_support.hpp"
#include "runner/evaluate.hpp"
#include "runner/log.hpp"
#include "runner/numbers.hpp"
#include "runner/trace.hpp"
#include "runner/viewer.hpp"
#include "sim/error.hpp"

namespace automode::runner {

namespace {

// A 20-robot, 250-s trace is about 1.5 MB; this leaves room for large swarms and long runs.
constexpr std::size_t kMaxTraceBytes = std::size_t{256} << 20;

nlohmann::json read_trace(const std::string& path) {
  base::FileText file = base::read_regular_file(path, kMaxTraceBytes);
  const std::string problem = base::file_problem(path, file, "trace", kMaxTraceBytes);
  if (!problem.empty()) throw Error(problem);
  return parse_trace(file.text, path);
}

TracedRun simulate_pfsm(const std::vector<std::string>& tokens, const std::string& mission_path,
                        const std::string& model_path, std::uint32_t seed) {
  const fsm::Spec spec = grammar::parse(tokens);
  const sim::Mission mission = sim::load_mission(mission_path);
  const sim::Model model = load_model_or_reference(model_path);
  return trace_pfsm(spec, mission, model, seed);
}

TracedRun simulate_genome(const std::string& genome_path, const std::string& mission_path,
                          const std::string& model_path, std::uint32_t seed) {
  const evostick::Genome genome = evostick::read_genome(genome_path);
  const sim::Mission mission = sim::load_mission(mission_path);
  const sim::Model model = load_model_or_reference(model_path);
  return trace_genome(genome, mission, model, seed);
}

}  // namespace

bool is_json_path(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
}

double write_pfsm_trace(const std::vector<std::string>& pfsm_tokens, const std::string& mission,
                        const std::string& model, std::uint32_t seed, const std::string& path) {
  const TracedRun run = simulate_pfsm(pfsm_tokens, mission, model, seed);
  write_file_atomically(path, trace_text(run.trace));
  return run.score;
}

double write_genome_trace(const std::string& genome, const std::string& mission,
                          const std::string& model, std::uint32_t seed, const std::string& path) {
  const TracedRun run = simulate_genome(genome, mission, model, seed);
  write_file_atomically(path, trace_text(run.trace));
  return run.score;
}

int cmd_view(const std::vector<std::string>& all) {
  auto [args, tokens] = split_fsm(all);
  const bool has_pfsm = args.size() != all.size();
  CLI::App app(
      "Writes one self-contained HTML page (no network) that plays a run back: the arena, the "
      "robots coloured by behaviour, the PFSM and the score (docs/trace.md). Give a trace "
      "file, or --mission and --seed with a PFSM after --fsm-config (which ends the options, "
      "as in `run`) or an EvoStick --genome.",
      "automode view");
  std::string trace_path, output, mission_path, model_path, genome_path, seed_text;
  app.add_option("trace", trace_path, "a trace written by `run --trace FILE.json`");
  app.add_option("-o,--output", output, "the HTML file to write")->required()->check(path_value());
  app.add_option("--mission", mission_path, "mission file (TOML), to simulate the run")
      ->check(path_value());
  app.add_option("--seed", seed_text, "seed, an integer in [0, 2^32)");
  app.add_option("--model", model_path, "robot model file (default: the reference model)")
      ->check(path_value());
  app.add_option("--genome", genome_path, "an EvoStick genome file instead of a PFSM")
      ->check(path_value());
  app.footer(
      "Examples:\n"
      "  automode view --mission irace_scenarios/missions/aggregation.toml --seed 1 -o run.html "
      "--fsm-config --nstates 1 --s0 4 --att0 3\n"
      "  automode run --mission M --seed 1 --trace run.json --fsm-config ... && automode view "
      "run.json -o run.html\n");
  if (!parse_cli(app, args)) return 0;
  nlohmann::json trace;
  if (app.count("trace") > 0) {
    for (const char* flag : {"--mission", "--seed", "--model", "--genome"}) {
      if (app.count(flag) > 0)
        throw Error(
            fmt::format("view: {} simulates a run: give it or a trace file, not both", flag));
    }
    if (has_pfsm)
      throw Error("view: --fsm-config simulates a run: give it or a trace file, not both");
    refuse_same_files("view", {{"--output", output}}, {{"the trace argument", trace_path}});
    trace = read_trace(trace_path);
  } else {
    if (app.count("--mission") == 0)
      throw Error("view: give a trace file, or --mission and --seed with a PFSM or a genome");
    if (app.count("--seed") == 0) throw Error("view: --seed is required with --mission");
    const std::uint32_t seed = parse_seed(seed_text, "--seed");
    if (has_pfsm == (app.count("--genome") > 0))
      throw Error("view: give either a PFSM after --fsm-config or --genome");
    if (has_pfsm && tokens.empty()) throw Error("view: no PFSM after --fsm-config");
    refuse_same_files(
        "view", {{"--output", output}},
        {{"--mission", mission_path}, model_input(model_path), {"--genome", genome_path}});
    trace = has_pfsm ? simulate_pfsm(tokens, mission_path, model_path, seed).trace
                     : simulate_genome(genome_path, mission_path, model_path, seed).trace;
  }
  write_file_atomically(output, viewer_page(trace));
  log_info(fmt::format("view: wrote {} ({} steps, {} robots, score {})", output,
                       trace["steps"].get<int>(), trace["robots"].get<int>(),
                       format_number(trace["score"].get<double>())));
  return 0;
}

}  // namespace automode::runner

#include "runner/evostick_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <thread>

#include "base/files.hpp"
#include "base/numbers.hpp"
#include "base/parallel.hpp"
#include "evostick/evolution.hpp"
#include "evostick/genome.hpp"
#include "evostick/irace_parameters.hpp"
#include "evostick/perceptron.hpp"
#include "race/error.hpp"
#include "race/evaluator.hpp"
#include "race/progress.hpp"
#include "runner/cli_support.hpp"
#include "runner/console.hpp"
#include "runner/evaluate.hpp"
#include "runner/log.hpp"
#include "runner/numbers.hpp"
#include "runner/race_mpi.hpp"
#include "runner/stop_signals.hpp"
#include "runner/view_command.hpp"
#include "sim/error.hpp"
#include "sim/mission.hpp"
#include "sim/world.hpp"

namespace automode::runner {
namespace {

using Args = std::vector<std::string>;
using race::duration_text;

// The line each --help prints about the numbers it reads.
#define AUTOMODE_OUR_NUMBERS                                                          \
  "Numbers follow automode's strict decimal grammar (no +1, 01, .5, 1., 0x10, Inf): " \
  "docs/numbers.md\n"

constexpr const char* kUsage =
    "Usage: automode evostick <command> [options]\n"
    "\n"
    "EvoStick, the neuro-evolution baseline: a perceptron with 24 inputs and a bias driving\n"
    "the two wheels (50 weights in [-5, 5]), evolved by an elitist evolutionary algorithm.\n"
    "\n"
    "Commands:\n"
    "  design         evolve a genome for a mission within a budget of simulation runs\n"
    "  run            simulate a genome on a mission and print its score\n"
    "  target-runner  irace's target-runner protocol: ID IID SEED INSTANCE [BOUND] --w0 X ... "
    "--w49 X\n"
    "  grammar        print the irace parameter file of the 50 weights (evostick/evostick.txt)\n"
    "  random-genome  write a genome drawn uniformly in [-5, 5]\n"
    "\n"
    "A genome file is one line of 50 numbers, weight w[o*25 + i] for output o (0 left,\n"
    "1 right) and input i (0-7 proximity, 8-15 light, 16-18 ground, 19 neighbours, 20-23\n"
    "attraction projections, 24 bias).\n"
    "Run 'automode evostick <command> --help' for the options of a command.\n" AUTOMODE_OUR_NUMBERS;

// --- design

// A number of runs: an integer of our grammar (docs/numbers.md).
std::int64_t parse_budget(const std::string& text) {
  const auto parsed = base::parse_integer(text, base::Grammar::kOurs, 0,
                                          std::numeric_limits<std::int64_t>::max(), "--budget",
                                          /*negative_allowed=*/false);
  if (!parsed) throw Error(parsed.error);
  const std::int64_t v = parsed.value;
  try {
    evostick::split_budget(v);
  } catch (const Error& e) {
    throw Error(fmt::format("--budget: {}", e.what()));
  }
  return v;
}

nlohmann::json genome_json(const evostick::Genome& g) { return nlohmann::json(g); }

// `design --log`: one JSON line per generation, each written at once, opened as
// base::open_output_stream says (a new file, through a symbolic link, or straight to a device,
// fifo or /dev/stderr). An empty path, a directory or a failed write (/dev/full) is an error
// naming the file.
class GenerationLog {
 public:
  // `append`: a resumed design adds its lines to the log of its first part.
  explicit GenerationLog(const std::string& path, bool append = false) : path_(path) {
    if (path.empty()) throw Error("--log: empty path");
    std::string problem;
    fd_ = base::open_output_stream(path, problem, append);
    if (fd_ < 0) throw Error(fmt::format("--log: {}: {}", path, problem));
  }
  ~GenerationLog() { ::close(fd_); }
  GenerationLog(const GenerationLog&) = delete;
  GenerationLog& operator=(const GenerationLog&) = delete;

  void write(const nlohmann::json& record) {
    const std::string line = record.dump() + "\n";
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0)
        throw Error(fmt::format("--log: {}: cannot write ({})", path_, std::strerror(errno)));
      done += static_cast<std::size_t>(n);
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
};

// --- design over MPI, and its checkpoints (docs/evostick.md, "MPI" and "Resuming")

// The cost of each experiment of a batch: one run of the genome its command line holds
// (format_genome's text) with its seed on the design's mission and model, negated as the
// race's costs are. EvoStick's evaluations as the MPI evaluator ships them (docs/mpi.md); the
// score is the Fitness's, so a design gives the same genome over MPI as on threads.
class GenomeEvaluator final : public race::Evaluator {
 public:
  GenomeEvaluator(const sim::Mission& mission, const sim::Model& model, int threads)
      : mission_(mission), model_(model), threads_(threads) {}
  std::vector<race::Result> evaluate(const std::vector<race::Experiment>& batch) override {
    std::vector<evostick::Genome> genomes;
    genomes.reserve(batch.size());
    for (const race::Experiment& e : batch)
      genomes.push_back(evostick::parse_genome(e.command_line, "MPI experiment"));
    std::vector<race::Result> results(batch.size());
    const std::size_t done = base::parallel_for(
        batch.size(), threads_,
        [&](std::size_t k) {
          results[k].cost =
              -sim::run(mission_, model_, evostick::perceptron_factory(genomes[k]), batch[k].seed)
                   .score;
        },
        {.stop = &StopSignals::stop_flag(), .on_done = {}});
    if (done != batch.size()) throw race::RaceError("interrupted");
    return results;
  }

 private:
  const sim::Mission& mission_;
  const sim::Model& model_;
  int threads_;
};

// FNV-1a of a file's bytes: a checkpoint names the mission and model it was made with.
std::uint64_t file_hash(const std::string& path) {
  const base::FileText file = base::read_regular_file(path, std::size_t{64} << 20);
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : file.text) h = (h ^ c) * 1099511628211ull;
  return h;
}

// What a checkpoint must match to be resumed: the design's seed, budget, mission and model.
nlohmann::json design_identity(std::uint32_t seed, std::int64_t budget,
                               const std::string& mission_path, const std::string& model_path) {
  return {{"seed", seed},
          {"budget", budget},
          {"mission", mission_path},
          {"mission_fnv1a", fmt::format("{:016x}", file_hash(mission_path))},
          {"model", model_path.empty() ? "reference" : model_path},
          {"model_fnv1a",
           fmt::format("{:016x}",
                       file_hash(model_path.empty() ? sim::reference_model_path() : model_path))}};
}

std::string checkpoint_text(const evostick::Checkpoint& c, const nlohmann::json& identity) {
  nlohmann::json population = nlohmann::json::array();
  for (const evostick::Genome& g : c.population) population.push_back(genome_json(g));
  const nlohmann::json j = {{"format", "automode evostick checkpoint 1"},
                            {"design", identity},
                            {"generations_done", c.generations_done},
                            {"runs", c.runs},
                            {"rng", c.rng_state},
                            {"best", genome_json(c.best)},
                            {"best_fitness", c.best_fitness},
                            {"best_per_generation", c.best_per_generation},
                            {"mean_per_generation", c.mean_per_generation},
                            {"last_fitness", c.last_fitness},
                            {"population", population}};
  return j.dump() + "\n";
}

// What checkpoint_text can write and a hand edit might break (docs/evostick.md, "Resuming"): no
// key of its own, every weight in [-5, 5], every fitness finite, and as many runs as its
// generations took. (Evolution::run checks the counts against the design's generations.)
void check_checkpoint(const evostick::Checkpoint& c, const nlohmann::json& j,
                      const std::string& path) {
  const auto fail = [&](const std::string& what) {
    throw Error(fmt::format("--resume: {}: {}", path, what));
  };
  // The keys are those checkpoint_text writes.
  const nlohmann::json shape = nlohmann::json::parse(checkpoint_text({}, nullptr));
  for (const auto& [key, value] : j.items())
    if (!shape.contains(key))
      fail(fmt::format("unknown key \"{}\" (not written by automode)", key));
  const auto check_genome = [&](const evostick::Genome& g, const std::string& where) {
    for (std::size_t w = 0; w < g.size(); ++w)
      if (!(std::fabs(g[w]) <= evostick::kWeightBound))
        fail(fmt::format("{} weight {} is {}, outside [-5, 5]", where, w, human_number(g[w])));
  };
  check_genome(c.best, "best:");
  for (std::size_t k = 0; k < c.population.size(); ++k)
    check_genome(c.population[k], fmt::format("population[{}]:", k));
  const auto check_finite = [&](const std::vector<double>& v, const char* where) {
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k])) fail(fmt::format("{}[{}] is not a finite fitness", where, k));
  };
  check_finite({c.best_fitness}, "best_fitness");
  check_finite(c.best_per_generation, "best_per_generation");
  check_finite(c.mean_per_generation, "mean_per_generation");
  check_finite(c.last_fitness, "last_fitness");
  const std::int64_t runs =
      std::int64_t{c.generations_done} * evostick::kPopulation * evostick::kRunsPerGeneration;
  if (c.generations_done < 0 || c.runs != runs)
    fail(fmt::format("runs is {}, but {} generations make {}", c.runs, c.generations_done, runs));
}

// Reads a checkpoint written by checkpoint_text for the design `identity`; throws Error naming
// the file for anything else.
evostick::Checkpoint read_checkpoint(const std::string& path, const nlohmann::json& identity) {
  constexpr std::size_t kMaxBytes = std::size_t{16} << 20;
  const base::FileText file = base::read_regular_file(path, kMaxBytes);
  if (file.problem == base::FileText::Problem::kMissing)
    throw Error(fmt::format(
        "--resume: {}: no checkpoint (a design writes it after its first generation, and "
        "removes it when it finishes)",
        path));
  if (const std::string problem = base::file_problem(path, file, "checkpoint", kMaxBytes);
      !problem.empty())
    throw Error(fmt::format("--resume: {}", problem));
  const nlohmann::json j = nlohmann::json::parse(file.text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("format") ||
      j.at("format") != "automode evostick checkpoint 1" || !j.contains("design") ||
      !j.at("design").is_object())
    throw Error(fmt::format("--resume: {}: not an automode evostick checkpoint", path));
  if (j.at("design") != identity) {
    std::string what;
    for (const auto& [key, value] : identity.items())
      if (!j.at("design").contains(key) || j.at("design").at(key) != value) {
        what = key;
        break;
      }
    throw Error(fmt::format(
        "--resume: {}: made by another design (its {} differs): give the same --mission, "
        "--model, --budget and --seed",
        path, what.empty() ? "settings" : what));
  }
  // A genome is kWeights numbers: get<Genome>() would drop any beyond them, or fail on fewer
  // without saying which.
  const auto weights = [&](const nlohmann::json& genome, const std::string& where) {
    if (genome.is_array() && genome.size() != evostick::kWeights)
      throw Error(fmt::format("--resume: {}: {}: {} weights, not {}", path, where, genome.size(),
                              evostick::kWeights));
  };
  if (j.contains("best")) weights(j.at("best"), "best");
  if (j.contains("population") && j.at("population").is_array())
    for (std::size_t k = 0; k < j.at("population").size(); ++k)
      weights(j.at("population")[k], fmt::format("population[{}]", k));
  evostick::Checkpoint c;
  try {
    c.generations_done = j.at("generations_done").get<int>();
    c.runs = j.at("runs").get<std::int64_t>();
    c.rng_state = j.at("rng").get<std::string>();
    c.best = j.at("best").get<evostick::Genome>();
    c.best_fitness = j.at("best_fitness").get<double>();
    c.best_per_generation = j.at("best_per_generation").get<std::vector<double>>();
    c.mean_per_generation = j.at("mean_per_generation").get<std::vector<double>>();
    c.last_fitness = j.at("last_fitness").get<std::vector<double>>();
    c.population = j.at("population").get<std::vector<evostick::Genome>>();
  } catch (const nlohmann::json::exception&) {
    throw Error(
        fmt::format("--resume: {}: a field of the checkpoint is missing or malformed", path));
  }
  check_checkpoint(c, j, path);
  return c;
}

int cmd_design(const Args& args) {
  CLI::App app(
      "Evolves an EvoStick genome for a mission (docs/evostick.md): population 100, 20 elites, "
      "80 mutated offspring per generation, every genome evaluated on the same 10 seeds per "
      "generation, then the last population post-evaluated on common fresh seeds in "
      "[2^31, 2^32). The budget is split as in the paper's Table 2 (10000: 8 generations + "
      "20 post-evaluation runs per genome; 50000: 40 + 100; 200000: 150 + 500), otherwise "
      "G = max(1, floor(0.8 B / 1000)) generations and floor((B - 1000 G) / 100) "
      "post-evaluation runs. Progress goes to stderr; the best genome so far is written to "
      "--out after every generation, the post-evaluation winner at the end. Ctrl-C stops "
      "(exit status 130) leaving the best genome so far in --out.",
      "automode evostick design");
  std::string mission_path, model_path, budget_text, seed_text, out_path, parallel_text, log_path;
  std::string log_level, evaluator = "threads", checkpoint_path;
  bool quiet = false, resume = false;
  app.add_option("--mission", mission_path, "mission file (TOML)")->required()->check(path_value());
  app.add_option("--model", model_path, "robot model file (default: the reference model)")
      ->check(path_value());
  app.add_option("--budget", budget_text, "simulation runs, at least 1100")->required();
  app.add_option("--seed", seed_text, "design seed, an integer in [0, 2^32)")->required();
  app.add_option("--out", out_path, "genome file to write")->required()->check(path_value());
  app.add_option("--parallel", parallel_text, "threads (default: all hardware threads)");
  app.add_option("--log", log_path, "write one JSON line per generation to this file")
      ->check(path_value());
  app.add_option("--evaluator", evaluator,
                 "threads (the default), or mpi: spread each generation's runs over the ranks "
                 "of `mpirun -np N` (docs/mpi.md), --parallel threads each (default 1)")
      ->check(CLI::IsMember({"threads", "mpi"}))
      ->type_name("threads|mpi");
  app.add_option("--checkpoint", checkpoint_path,
                 "the state written after every generation, to --resume from (default: "
                 "OUT.checkpoint.json; removed when the design finishes)")
      ->check(path_value());
  app.add_flag("--resume", resume,
               "continue the design from its checkpoint (the last finished generation), with "
               "the same --mission, --model, --budget and --seed");
  app.add_flag("--quiet", quiet, "the log level warn: no plan or progress on stderr");
  app.add_option("--log-level", log_level,
                 "what stderr shows: error, warn, info (the default: the plan and progress), "
                 "debug (each generation's fitnesses too) or trace; above AUTOMODE_LOG_LEVEL")
      ->type_name("LEVEL");
  app.footer(
      "Example: automode evostick design --mission irace_scenarios/missions/"
      "aggregation.toml --budget 10000 --seed 1 --out genome.txt\n" AUTOMODE_OUR_NUMBERS);
  if (!parse_cli(app, args)) return 0;
  // --quiet lowers the level to warn; --log-level, when given, decides.
  if (app.count("--log-level") > 0)
    set_log_level(parse_log_level(log_level, "--log-level"));
  else if (quiet && runner::log_level() < spdlog::level::warn)
    set_log_level(spdlog::level::warn);
  const std::uint32_t seed = parse_seed(seed_text, "--seed");
  const std::int64_t budget = parse_budget(budget_text);
  const bool mpi = evaluator == "mpi";
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads =
      parallel_text.empty() ? (mpi ? 1 : hardware) : parse_count(parallel_text, "--parallel", 4096);
  // Under MPI every rank reads the same mission and model; ranks 1.. only evaluate
  // (docs/mpi.md). A worker whose set-up fails answers rank 0 with its error.
  if (mpi) start_mpi("evostick design: --evaluator mpi", "evostick design");
  if (mpi && mpi_rank() > 0) {
    StopSignals worker_signals;
    std::optional<sim::Mission> worker_mission;
    std::optional<sim::Model> worker_model;
    try {
      worker_mission.emplace(sim::load_mission(mission_path));
      worker_model.emplace(load_model_or_reference(model_path));
    } catch (const std::exception& error) {
      return serve_mpi(nullptr, error.what());
    }
    GenomeEvaluator local(*worker_mission, *worker_model, threads);
    return serve_mpi(&local, "");
  }
  // Declared before the guard, so they outlive it: its finish_mpi() asks the MPI evaluator.
  std::unique_ptr<GenomeEvaluator> local;
  std::unique_ptr<race::Evaluator> spread;
  MpiStats mpi_stats;
  // Rank 0: the workers stop when the design ends, however it ends.
  const MpiJobEnd mpi_end(mpi_stats, mpi);
  std::optional<sim::Mission> loaded_mission;
  std::optional<sim::Model> loaded_model;
  try {
    loaded_mission.emplace(sim::load_mission(mission_path));
    loaded_model.emplace(load_model_or_reference(model_path));
  } catch (const std::exception& error) {
    if (!mpi) throw;
    return fail_mpi_setup(error, mpi_stats);  // the workers read the same files and stay quiet
  }
  const sim::Mission& mission = *loaded_mission;
  const sim::Model& model = *loaded_model;
  // Fail now, not after the first generation, when --out or --log cannot be written.
  if (const std::string problem = base::check_writable(out_path); !problem.empty())
    throw Error(fmt::format("--out: {}: {}", out_path, problem));
  // The checkpoint: --checkpoint, else beside a regular --out (none beside a device, fifo or
  // descriptor: /dev/stdout.checkpoint.json is no place for one).
  if (checkpoint_path.empty() && base::is_replaced_file(out_path))
    checkpoint_path = out_path + ".checkpoint.json";
  if (resume && checkpoint_path.empty())
    throw Error(
        fmt::format("--resume: --out {} is not a regular file: give --checkpoint FILE", out_path));
  // The checkpoint is removed when the design ends: over --out or --log it would take them along.
  std::vector<NamedPath> outputs = {{"--out", out_path}, {"--checkpoint", checkpoint_path}};
  if (app.count("--log") > 0) outputs.push_back({"--log", log_path});
  refuse_same_files("evostick design", outputs,
                    {{"--mission", mission_path}, model_input(model_path)});
  const nlohmann::json identity = design_identity(seed, budget, mission_path, model_path);
  std::optional<evostick::Checkpoint> resumed;
  if (resume) {
    resumed = read_checkpoint(checkpoint_path, identity);
  } else if (const base::FileKind kind = base::file_kind(checkpoint_path);
             !checkpoint_path.empty() && kind == base::FileKind::kRegular) {
    throw Error(fmt::format(
        "--checkpoint {}: exists (an unfinished design): continue it with --resume, or remove "
        "it",
        checkpoint_path));
  } else if (!checkpoint_path.empty() && kind != base::FileKind::kMissing) {
    throw Error(fmt::format("--checkpoint {}: is {}, not a checkpoint file", checkpoint_path,
                            base::file_kind_name(kind)));
  }
  if (!checkpoint_path.empty())
    if (const std::string problem = base::check_writable(checkpoint_path); !problem.empty())
      throw Error(fmt::format("--checkpoint: {}: {}", checkpoint_path, problem));
  std::optional<GenerationLog> log;
  if (app.count("--log") > 0) log.emplace(log_path, resume);

  evostick::EvolutionSettings settings;
  settings.budget = budget;
  settings.seed = seed;
  settings.threads = threads;
  settings.stop = &StopSignals::stop_flag();
  if (mpi) {
    local = std::make_unique<GenomeEvaluator>(mission, model, threads);
    spread = make_mpi_evaluator(*local, mpi_stats);
    const std::string genome_mission = mission_path;
    settings.batch = [&spread, genome_mission](const std::vector<evostick::GenomeRun>& runs) {
      std::vector<race::Experiment> batch(runs.size());
      for (std::size_t k = 0; k < runs.size(); ++k) {
        batch[k].configuration_id = static_cast<int>(k) + 1;
        batch[k].instance_index = 1;
        batch[k].instance = genome_mission;
        batch[k].seed = runs[k].second;
        batch[k].command_line = evostick::format_genome(*runs[k].first);
        batch[k].command_line.pop_back();  // the line's newline
      }
      std::vector<double> scores;
      try {
        for (const race::Result& r : spread->evaluate(batch)) scores.push_back(-r.cost);
      } catch (const race::RaceError&) {
        if (!StopSignals::stop_flag().load()) throw;
        scores.clear();  // interrupted
      }
      return scores;
    };
  }
  evostick::Evolution evolution(settings, [&](const evostick::Genome& g, std::uint32_t s) {
    return sim::run(mission, model, evostick::perceptron_factory(g), s).score;
  });
  const evostick::BudgetSplit split = evolution.split();
  auto say = [&](const std::string& line) {
    if (!quiet) log_info(line);
  };
  say(fmt::format(
      "# automode evostick design: budget {} runs = {} generations x 100 genomes x "
      "10 seeds + post-evaluation of 100 genomes x {} seeds ({} runs); seed {}; {} "
      "thread{}{}\n",
      budget, split.generations, split.post_runs, split.runs(), seed, threads,
      threads == 1 ? "" : "s", mpi ? fmt::format(" on each of {} MPI ranks", mpi_size()) : ""));
  if (resumed)
    say(fmt::format("# resuming from {}: {} of {} generations done, {} runs\n", checkpoint_path,
                    resumed->generations_done, split.generations, resumed->runs));

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  StopSignals stop_signals;  // SIGINT, SIGTERM and SIGHUP end the design cleanly
  const auto save_checkpoint = [&](const evostick::Checkpoint& c) {
    if (!checkpoint_path.empty())
      write_file_atomically(checkpoint_path, checkpoint_text(c, identity));
  };
  const evostick::Outcome outcome = evolution.run(
      [&](const evostick::GenerationReport& r) {
        evostick::write_genome(out_path, r.best_genome);
        const double t = elapsed();
        const double eta = t * static_cast<double>(r.budget - r.runs) /
                           static_cast<double>(std::max<std::int64_t>(r.runs, 1));
        if (log_enabled(spdlog::level::debug) && !r.fitness.empty()) {
          std::string fitness;
          for (std::size_t k = 0; k < r.fitness.size(); ++k)
            fitness += fmt::format("{}{}", k == 0 ? "" : " ", human_number(r.fitness[k]));
          log_debug(fmt::format("generation {}: fitness of genomes 0-{}: {}", r.generation,
                                r.fitness.size() - 1, fitness));
        }
        if (!quiet && log_enabled(spdlog::level::info))
          Console::err().progress(
              fmt::format("generation {}/{}: best {} (genome {}), mean {}, budget {}/{} runs, "
                          "elapsed {}, ETA {}",
                          r.generation, r.generations, human_number(r.best_fitness), r.best,
                          human_number(r.mean_fitness), r.runs, r.budget, duration_text(t),
                          duration_text(eta)),
              r.runs, r.budget);
        if (log) {
          nlohmann::json line = {{"generation", r.generation},
                                 {"generations", r.generations},
                                 {"seeds", r.seeds},
                                 {"fitness", r.fitness},
                                 {"best", r.best},
                                 {"best_fitness", r.best_fitness},
                                 {"mean_fitness", r.mean_fitness},
                                 {"runs", r.runs},
                                 {"budget", r.budget},
                                 {"elapsed_s", t},
                                 {"best_genome", genome_json(r.best_genome)}};
          log->write(line);
        }
      },
      save_checkpoint, resumed ? &*resumed : nullptr);

  Console::err().end_progress();
  if (outcome.interrupted) {
    if (log) log->write({{"interrupted", true}, {"generations_done", outcome.generations_done}});
    if (outcome.has_best)
      log_error(fmt::format(
          "automode evostick design: interrupted after {} of {} generations; "
          "the best genome of generation {} (mean {}) is in {}{}",
          outcome.generations_done, split.generations, outcome.generations_done,
          human_number(outcome.best_fitness), out_path,
          checkpoint_path.empty()
              ? std::string()
              : fmt::format("; continue with --resume (checkpoint {})", checkpoint_path)));
    else
      log_error(
          "automode evostick design: interrupted before the first generation finished; "
          "no genome written");
    const int signal = StopSignals::received();
    return StopSignals::exit_status(signal != 0 ? signal : SIGINT);
  }
  evostick::write_genome(out_path, outcome.best);
  if (!checkpoint_path.empty())
    std::remove(checkpoint_path.c_str());  // a finished design has nothing to resume
  if (mpi) {
    std::string counts;
    for (std::uint64_t n : mpi_stats.per_rank()) counts += fmt::format(" {}", n);
    log_info(
        fmt::format("# MPI: {} ranks; runs evaluated by rank 0, 1, ...:{}", mpi_size(), counts));
  }
  if (log) {
    nlohmann::json line = {{"post_evaluation",
                            {{"first_seed", outcome.post_first_seed},
                             {"seeds", split.post_runs},
                             {"fitness", outcome.post_fitness},
                             {"winner", outcome.winner},
                             {"winner_fitness", outcome.best_fitness},
                             {"winner_generation_fitness", outcome.winner_generation_fitness}}},
                           {"runs", outcome.runs},
                           {"elapsed_s", elapsed()},
                           {"genome", genome_json(outcome.best)}};
    log->write(line);
  }
  say(
      fmt::format("post-evaluation: 100 genomes x {} seeds from {}: winner genome {} of "
                  "generation {} (mean {} there)\n",
                  split.post_runs, outcome.post_first_seed, outcome.winner, split.generations,
                  human_number(outcome.winner_generation_fitness)));
  say(fmt::format(
      "done: {} runs in {}; post-evaluation mean of the winner {}; genome written to "
      "{}\n",
      outcome.runs, duration_text(elapsed()), human_number(outcome.best_fitness), out_path));
  return 0;
}

// --- run

int cmd_run(const Args& args) {
  CLI::App app(
      "Simulates an EvoStick genome on a mission and prints \"Score <value>\", like "
      "`automode run`.",
      "automode evostick run");
  std::string mission_path, model_path, genome_path, seed_text, runs_text = "1", trace_path;
  bool quiet = false;
  app.add_option("--mission", mission_path, "mission file (TOML)")->required()->check(path_value());
  app.add_option("--trace", trace_path,
                 "write the run's trace as JSON for `automode view` (FILE.json, one run only, "
                 "docs/trace.md)")
      ->check(path_value());
  app.add_option("--model", model_path, "robot model file (default: the reference model)")
      ->check(path_value());
  app.add_option("--genome", genome_path, "genome file (one line of 50 weights)")
      ->required()
      ->check(path_value());
  app.add_option("--seed", seed_text, "seed, an integer in [0, 2^32)")->required();
  app.add_option("--runs", runs_text, "run seeds S..S+K-1 and print a summary on stderr");
  app.add_flag("--quiet", quiet, "print bare numbers");
  app.footer(
      "Example: automode evostick run --mission irace_scenarios/missions/aggregation.toml "
      "--genome genome.txt --seed 2147483648 --runs 30\n" AUTOMODE_OUR_NUMBERS);
  if (!parse_cli(app, args)) return 0;
  const auto [seed, runs] = parse_seed_runs(seed_text, runs_text);
  refuse_same_files(
      "evostick run", {{"--trace", trace_path}},
      {{"--mission", mission_path}, model_input(model_path), {"--genome", genome_path}});
  if (app.count("--trace") > 0) {
    if (!is_json_path(trace_path)) throw Error("evostick run: --trace: expected a FILE.json");
    if (runs != 1) throw Error("--trace: needs a single run (--runs 1)");
    const double score =
        write_genome_trace(genome_path, mission_path, model_path, seed, trace_path);
    print_score(score, quiet);
    return 0;
  }
  const evostick::Genome genome = evostick::read_genome(genome_path);
  const sim::Mission mission = sim::load_mission(mission_path);
  const sim::Model model = load_model_or_reference(model_path);
  const sim::ControllerFactory factory = evostick::perceptron_factory(genome);
  std::vector<double> scores;
  for (int k = 0; k < runs; ++k) {
    const double score =
        sim::run(mission, model, factory, seed + static_cast<std::uint32_t>(k)).score;
    scores.push_back(score);
    print_score(score, quiet);
  }
  if (runs > 1) log_info(summary_line(scores));
  return 0;
}

// --- target-runner

int cmd_target_runner(const Args& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::fputs(
        "Usage: automode evostick target-runner ID IID SEED INSTANCE [BOUND] --w0 X ... --w49 X\n"
        "irace's target-runner protocol for EvoStick genomes (parameter file\n"
        "evostick/evostick.txt, printed by `automode evostick grammar`): simulates the genome\n"
        "of the 50 weights on the mission file INSTANCE with SEED and prints the negated score\n"
        "(irace minimises) as the only output. BOUND is irace's boundMax, present when the\n"
        "fifth argument is a bare number; it is ignored. On error: one line on stderr, exit\n"
        "status 1.\n"
        "Numbers: SEED and the weights our strict decimal grammar, BOUND R's: docs/numbers.md\n",
        stdout);
    return 0;
  }
  if (args.size() < 5)
    throw Error(
        fmt::format("evostick target-runner: expected ID IID SEED INSTANCE [BOUND] --w0 X "
                    "... --w49 X, got {} argument{}",
                    args.size(), args.size() == 1 ? "" : "s"));
  const std::uint32_t seed = parse_seed(args[2], "evostick target-runner: SEED");
  const std::string& instance = args[3];
  std::size_t first = 4;
  if (is_bare_number(args[4])) ++first;
  const Args tokens(args.begin() + static_cast<std::ptrdiff_t>(first), args.end());
  evostick::Genome genome{};
  try {
    genome = evostick::parse_weight_options(tokens);
  } catch (const Error& e) {
    throw Error(fmt::format("evostick target-runner: {}", e.what()));
  }
  const sim::Mission mission = sim::load_mission(instance);
  const sim::Model model = sim::reference_model();
  const double score = sim::run(mission, model, evostick::perceptron_factory(genome), seed).score;
  std::fputs((format_number(-score) + "\n").c_str(), stdout);
  return 0;
}

// --- grammar, random-genome

int cmd_grammar(const Args& args) {
  CLI::App app(
      "Prints the irace parameter file of the 50 EvoStick weights (the checked-in "
      "copy is evostick/evostick.txt).",
      "automode evostick grammar");
  std::string output;
  app.add_option("--output", output, "write to this file instead of stdout")->check(path_value());
  if (!parse_cli(app, args)) return 0;
  const std::string text = evostick::irace_parameters();
  if (output.empty()) {
    std::fputs(text.c_str(), stdout);
    return 0;
  }
  write_file_atomically(output, text);
  return 0;
}

int cmd_random_genome(const Args& args) {
  CLI::App app(
      "Draws a genome with every weight uniform in [-5, 5): the first genome of the "
      "initial population of `automode evostick design --seed S`.",
      "automode evostick random-genome");
  std::string seed_text, out_path;
  app.add_option("--seed", seed_text, "seed, an integer in [0, 2^32)")->required();
  app.add_option("--out", out_path, "genome file to write (default: stdout)")->check(path_value());
  app.footer(AUTOMODE_OUR_NUMBERS);
  if (!parse_cli(app, args)) return 0;
  sim::Rng rng(parse_seed(seed_text, "--seed"), evostick::kEvolutionStream);
  const evostick::Genome genome = evostick::random_genome(rng);
  if (out_path.empty()) {
    std::fputs(evostick::format_genome(genome).c_str(), stdout);
  } else {
    evostick::write_genome(out_path, genome);
  }
  return 0;
}

}  // namespace

int cmd_evostick(const Args& args) {
  if (args.empty()) {
    log_error(kUsage);  // no subcommand: an error, with the usage
    return 1;
  }
  const std::string& cmd = args[0];
  const Args rest(args.begin() + 1, args.end());
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (cmd == "design") return cmd_design(rest);
  if (cmd == "run") return cmd_run(rest);
  if (cmd == "target-runner") return cmd_target_runner(rest);
  if (cmd == "grammar") return cmd_grammar(rest);
  if (cmd == "random-genome") return cmd_random_genome(rest);
  throw Error(fmt::format("evostick: unknown command \"{}\" (try automode evostick --help)", cmd));
}

}  // namespace automode::runner

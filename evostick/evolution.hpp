#pragma once
// evostick::Evolution: EvoStick's evolutionary algorithm (docs/evostick.md; the paper's Sect. 5.1
// and Table 2). Population 100, initial weights U(-5, 5); per generation every individual is
// evaluated on the same 10 seeds and its fitness is the mean score (maximised); the top 20
// (ties broken by the lower population index) are kept unchanged and 80 offspring each copy
// a uniformly chosen elite and add N(0, 1) to every weight, clamped to [-5, 5]. After the last
// generation the population just evaluated (before any new offspring) is post-evaluated on P
// common fresh seeds; the individual with the best post-evaluation mean wins.
//
// Randomness: every draw comes from one sim::Rng, seeded with the design seed on the stream
// kEvolutionStream (distinct from every stream of a simulation), in this order: the initial
// population (individual by individual, weight by weight, 50 uniform draws each); then per
// generation its 10 seeds (each the top 31 bits of one draw, so in [0, 2^31); a seed equal
// to an earlier one of the same generation is redrawn), and, after every generation but the
// last, the offspring one by one (one uniform_int(20) for the parent, then one N(0, 1) per
// weight in index order); after the last generation one draw b = uniform_int(2^31 - P + 1)
// fixes the post-evaluation seeds 2^31 + b, ..., 2^31 + b + P - 1, in [2^31, 2^32) and so
// distinct from every generation seed. A score therefore depends only on (genome, seed), and
// the whole design only on the design seed, never on the thread count.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "evostick/genome.hpp"
#include "sim/rng.hpp"

namespace automode::evostick {

inline constexpr int kPopulation = 100;
inline constexpr int kElite = 20;
inline constexpr int kRunsPerGeneration = 10;
inline constexpr double kMutationSd = 1.0;
inline constexpr std::uint64_t kEvolutionStream = 0x45564F00;  // "EVO"; low 3 bits 0
inline constexpr std::int64_t kMinBudget = 1100;
inline constexpr std::int64_t kMaxBudget = 10000000000;  // 10^10 runs

// How a budget of simulation runs is spent: generations · 100 · 10 runs of evolution, then
// post_runs runs for each of the 100 individuals of the last generation.
struct BudgetSplit {
  int generations = 0;
  int post_runs = 0;
  std::int64_t evolution_runs() const {
    return static_cast<std::int64_t>(generations) * kPopulation * kRunsPerGeneration;
  }
  std::int64_t post_evaluation_runs() const {
    return static_cast<std::int64_t>(post_runs) * kPopulation;
  }
  std::int64_t runs() const { return evolution_runs() + post_evaluation_runs(); }
};

// Table 2 of the paper for 10,000 (8 generations, 20 post-evaluation runs), 50,000 (40, 100)
// and 200,000 (150, 500); for any other budget B, G = max(1, floor(0.8·B / 1000)) and
// P = floor((B - 1000·G) / 100). Throws automode::Error naming the budget when B < 1,100
// (less than one generation and one post-evaluation run per individual) or B > 10^10.
BudgetSplit split_budget(std::int64_t budget);

// The ranking of a generation: population indices by decreasing fitness, ties by index.
std::vector<int> rank_by_fitness(const std::vector<double>& fitness);
// Adds N(0, kMutationSd) to every weight in index order and clamps it to [-5, 5].
void mutate(Genome& genome, sim::Rng& rng);

// The score of one run of `genome` with `seed` (higher is better). Called concurrently from
// several threads: it must depend only on its arguments.
using Fitness = std::function<double(const Genome& genome, std::uint32_t seed)>;

// The scores of a list of runs (a genome and a seed each), in order: one generation's
// evaluations, or the post-evaluation's. For evaluators that take a whole batch at once (MPI,
// docs/mpi.md). Returns fewer scores than runs when interrupted; throws on a failure.
using GenomeRun = std::pair<const Genome*, std::uint32_t>;
using BatchFitness = std::function<std::vector<double>(const std::vector<GenomeRun>& runs)>;

// Where a design stands after a finished generation: all a resumed design needs to go on as if
// it had never stopped (docs/evostick.md, "Resuming").
struct Checkpoint {
  int generations_done = 0;
  // What comes next: the population of generation generations_done + 1, or, after the last
  // generation, the population to post-evaluate; and the generator as it is then.
  std::vector<Genome> population;
  std::string rng_state;  // sim::Rng::state()
  std::int64_t runs = 0;  // runs done
  std::vector<double> best_per_generation, mean_per_generation;
  Genome best{};  // the best genome of the last finished generation
  double best_fitness = 0.0;
  std::vector<double> last_fitness;  // the last finished generation's fitness, by genome
};

struct EvolutionSettings {
  std::int64_t budget = 10000;  // simulation runs, split by split_budget
  std::uint32_t seed = 0;       // the design seed
  int threads = 1;              // evaluation threads (< 1 means 1); results never depend on it
  // When given and raised (e.g. by a SIGINT handler), no new run starts and run() returns
  // with Outcome::interrupted. Must outlive run().
  const std::atomic<bool>* stop = nullptr;
  // When set, evaluates each generation (and the post-evaluation) as one batch instead of
  // calling the Fitness on `threads` threads; results must be the Fitness's.
  BatchFitness batch;
};

// What a generation found, reported after its evaluations.
struct GenerationReport {
  int generation = 0;                // 1-based
  int generations = 0;               // G
  std::vector<std::uint32_t> seeds;  // the 10 common seeds
  std::vector<double> fitness;       // mean score of each individual, in population order
  int best = 0;                      // population index of the best (ties: lowest index)
  Genome best_genome{};
  double best_fitness = 0.0;
  double mean_fitness = 0.0;  // mean of `fitness`
  std::int64_t runs = 0;      // runs done so far (this generation included)
  std::int64_t budget = 0;    // runs the whole design will do (BudgetSplit::runs)
};

struct Outcome {
  BudgetSplit split;
  bool interrupted = false;
  int generations_done = 0;
  std::int64_t runs = 0;  // fitness evaluations done
  std::vector<double> best_per_generation, mean_per_generation;
  // The winner: the post-evaluation winner when post_evaluated; otherwise (interrupted) the
  // best individual of the last finished generation, or nothing if none finished.
  bool has_best = false;
  Genome best{};
  double best_fitness = 0.0;  // its post-evaluation mean, or its generation mean
  bool post_evaluated = false;
  std::uint32_t post_first_seed = 0;       // post-evaluation seeds first .. first + P - 1
  std::vector<double> post_fitness;        // post-evaluation mean of each individual
  int winner = 0;                          // its index in the last population
  double winner_generation_fitness = 0.0;  // its mean in the last generation
};

class Evolution {
 public:
  using Listener = std::function<void(const GenerationReport&)>;

  // Throws automode::Error when the budget is too small (split_budget).
  Evolution(const EvolutionSettings& settings, Fitness fitness);

  const BudgetSplit& split() const { return split_; }

  // Runs the whole design. `on_generation` (optional) is called on the calling thread after
  // every generation's evaluations, then `on_checkpoint` (optional) with the state to resume
  // from. With `resume`, continues from that checkpoint (of a design with the same settings)
  // to the outcome the uninterrupted design gives. Rethrows an exception of the fitness
  // function; throws automode::Error for a checkpoint that does not fit the settings.
  using CheckpointListener = std::function<void(const Checkpoint&)>;
  Outcome run(const Listener& on_generation = {}, const CheckpointListener& on_checkpoint = {},
              const Checkpoint* resume = nullptr);

 private:
  bool evaluate(const std::vector<GenomeRun>& runs, std::vector<double>& scores) const;

  EvolutionSettings settings_;
  Fitness fitness_;
  BudgetSplit split_;
};

}  // namespace automode::evostick

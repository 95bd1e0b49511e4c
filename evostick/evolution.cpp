#include "evostick/evolution.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "base/parallel.hpp"
#include "sim/error.hpp"

namespace automode::evostick {

BudgetSplit split_budget(std::int64_t budget) {
  if (budget < kMinBudget)
    throw Error(
        fmt::format("budget {} is too small: EvoStick needs at least {} runs (one "
                    "generation of 100 x 10 runs and one post-evaluation run each)",
                    budget, kMinBudget));
  if (budget > kMaxBudget)
    throw Error(fmt::format("budget {} is too large (at most {} runs)", budget, kMaxBudget));
  if (budget == 10000) return {8, 20};
  if (budget == 50000) return {40, 100};
  if (budget == 200000) return {150, 500};
  // floor(0.8 B / 1000) in integers: exact for every B.
  const std::int64_t g = std::max<std::int64_t>(1, 8 * budget / 10000);
  const std::int64_t p = (budget - 1000 * g) / 100;
  return {static_cast<int>(g), static_cast<int>(p)};
}

std::vector<int> rank_by_fitness(const std::vector<double>& fitness) {
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return fitness[static_cast<std::size_t>(a)] > fitness[static_cast<std::size_t>(b)];
  });
  return order;
}

void mutate(Genome& genome, sim::Rng& rng) {
  for (double& w : genome)
    w = std::clamp(w + rng.normal(0.0, kMutationSd), -kWeightBound, kWeightBound);
}

Evolution::Evolution(const EvolutionSettings& settings, Fitness fitness)
    : settings_(settings), fitness_(std::move(fitness)), split_(split_budget(settings.budget)) {}

namespace {

std::vector<std::uint32_t> draw_seeds(sim::Rng& rng) {
  std::vector<std::uint32_t> seeds;
  while (seeds.size() < static_cast<std::size_t>(kRunsPerGeneration)) {
    const std::uint32_t s = rng.next_u32() >> 1;
    if (std::find(seeds.begin(), seeds.end(), s) == seeds.end()) seeds.push_back(s);
  }
  return seeds;
}

// Mean over each block of `per` consecutive scores, summed in order.
std::vector<double> block_means(const std::vector<double>& scores, std::size_t per) {
  std::vector<double> means(scores.size() / per);
  for (std::size_t i = 0; i < means.size(); ++i) {
    double sum = 0.0;
    for (std::size_t k = 0; k < per; ++k) sum += scores[i * per + k];
    means[i] = sum / static_cast<double>(per);
  }
  return means;
}

}  // namespace

// Scores of `runs` in order, with the batch evaluator when there is one, else the Fitness on
// the settings' threads; false when interrupted.
bool Evolution::evaluate(const std::vector<GenomeRun>& runs, std::vector<double>& scores) const {
  scores.assign(runs.size(), 0.0);
  if (settings_.batch) {
    std::vector<double> got = settings_.batch(runs);
    if (got.size() < runs.size()) return false;
    scores = std::move(got);
    scores.resize(runs.size());
    return true;
  }
  return base::parallel_for(
             runs.size(), settings_.threads,
             [&](std::size_t t) { scores[t] = fitness_(*runs[t].first, runs[t].second); },
             {.stop = settings_.stop, .on_done = {}}) == runs.size();
}

Outcome Evolution::run(const Listener& on_generation, const CheckpointListener& on_checkpoint,
                       const Checkpoint* resume) {
  Outcome out;
  out.split = split_;
  sim::Rng rng(settings_.seed, kEvolutionStream);
  std::vector<Genome> population(kPopulation);
  std::vector<double> last_fitness;
  int first_generation = 1;
  if (resume != nullptr) {
    if (resume->generations_done < 1 || resume->generations_done > split_.generations ||
        resume->population.size() != static_cast<std::size_t>(kPopulation) ||
        resume->last_fitness.size() != static_cast<std::size_t>(kPopulation) ||
        resume->best_per_generation.size() != static_cast<std::size_t>(resume->generations_done) ||
        resume->mean_per_generation.size() != static_cast<std::size_t>(resume->generations_done))
      throw Error(fmt::format("the checkpoint does not fit a design of {} generations",
                              split_.generations));
    try {
      rng = sim::Rng::from_state(resume->rng_state);
    } catch (const std::invalid_argument&) {
      throw Error("the checkpoint's random number generator state is not one");
    }
    population = resume->population;
    first_generation = resume->generations_done + 1;
    out.generations_done = resume->generations_done;
    out.runs = resume->runs;
    out.best_per_generation = resume->best_per_generation;
    out.mean_per_generation = resume->mean_per_generation;
    out.has_best = true;
    out.best = resume->best;
    out.best_fitness = resume->best_fitness;
    last_fitness = resume->last_fitness;
  } else {
    for (Genome& g : population) g = random_genome(rng);
  }

  const auto pop = static_cast<std::size_t>(kPopulation);
  const auto per = static_cast<std::size_t>(kRunsPerGeneration);
  std::vector<double> scores;
  std::vector<GenomeRun> runs(pop * per);
  for (int gen = first_generation; gen <= split_.generations; ++gen) {
    const std::vector<std::uint32_t> seeds = draw_seeds(rng);
    for (std::size_t t = 0; t < runs.size(); ++t) runs[t] = {&population[t / per], seeds[t % per]};
    if (!evaluate(runs, scores)) {
      out.interrupted = true;
      return out;
    }
    out.runs += static_cast<std::int64_t>(scores.size());

    GenerationReport report;
    report.generation = gen;
    report.generations = split_.generations;
    report.seeds = seeds;
    report.fitness = block_means(scores, per);
    const std::vector<int> ranking = rank_by_fitness(report.fitness);
    report.best = ranking.front();
    report.best_genome = population[static_cast<std::size_t>(report.best)];
    report.best_fitness = report.fitness[static_cast<std::size_t>(report.best)];
    report.mean_fitness = std::accumulate(report.fitness.begin(), report.fitness.end(), 0.0) /
                          static_cast<double>(pop);
    report.runs = out.runs;
    report.budget = split_.runs();
    out.generations_done = gen;
    out.best_per_generation.push_back(report.best_fitness);
    out.mean_per_generation.push_back(report.mean_fitness);
    out.has_best = true;
    out.best = report.best_genome;
    out.best_fitness = report.best_fitness;
    last_fitness = report.fitness;
    if (on_generation) on_generation(report);

    if (gen < split_.generations) {
      // Elites first, in rank order, unchanged; then the offspring.
      std::vector<Genome> next;
      next.reserve(pop);
      for (int e = 0; e < kElite; ++e)
        next.push_back(population[static_cast<std::size_t>(ranking[static_cast<std::size_t>(e)])]);
      while (next.size() < pop) {
        const auto parent = ranking[rng.uniform_int(static_cast<std::uint32_t>(kElite))];
        Genome child = population[static_cast<std::size_t>(parent)];
        mutate(child, rng);
        next.push_back(child);
      }
      population = std::move(next);
    }
    if (on_checkpoint) {
      Checkpoint c;
      c.generations_done = gen;
      c.population = population;
      c.rng_state = rng.state();
      c.runs = out.runs;
      c.best_per_generation = out.best_per_generation;
      c.mean_per_generation = out.mean_per_generation;
      c.best = out.best;
      c.best_fitness = out.best_fitness;
      c.last_fitness = last_fitness;
      on_checkpoint(c);
    }
  }

  // Post-evaluation of the last population on P common fresh seeds.
  const auto p = static_cast<std::size_t>(split_.post_runs);
  const std::uint32_t offset =
      rng.uniform_int(static_cast<std::uint32_t>((std::uint64_t{1} << 31) - p + 1));
  out.post_first_seed = static_cast<std::uint32_t>((std::uint64_t{1} << 31) + offset);
  std::vector<GenomeRun> post_runs(pop * p);
  for (std::size_t t = 0; t < post_runs.size(); ++t)
    post_runs[t] = {&population[t / p], out.post_first_seed + static_cast<std::uint32_t>(t % p)};
  std::vector<double> post;
  if (!evaluate(post_runs, post)) {
    out.interrupted = true;
    return out;
  }
  out.runs += static_cast<std::int64_t>(post.size());
  out.post_fitness = block_means(post, p);
  out.winner = rank_by_fitness(out.post_fitness).front();
  out.post_evaluated = true;
  out.best = population[static_cast<std::size_t>(out.winner)];
  out.best_fitness = out.post_fitness[static_cast<std::size_t>(out.winner)];
  out.winner_generation_fitness = last_fitness[static_cast<std::size_t>(out.winner)];
  return out;
}

}  // namespace automode::evostick

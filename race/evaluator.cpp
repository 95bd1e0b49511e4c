#include "race/evaluator.hpp"

#include <utility>

#include "base/parallel.hpp"

namespace automode::race {

CallbackEvaluator::CallbackEvaluator(Function f, int threads)
    : f_(std::move(f)), threads_(threads < 1 ? 1 : threads) {}

std::vector<Result> CallbackEvaluator::evaluate(const std::vector<Experiment>& batch) {
  std::vector<Result> results(batch.size());
  base::parallel_for(batch.size(), threads_, [&](std::size_t i) { results[i] = f_(batch[i]); });
  return results;
}

}  // namespace automode::race

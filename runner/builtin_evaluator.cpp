#include "runner/builtin_evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>

#include "base/numbers.hpp"
#include "base/parallel.hpp"
#include "grammar/codec.hpp"
#include "race/error.hpp"
#include "runner/evaluate.hpp"
#include "runner/numbers.hpp"
#include "sim/error.hpp"

namespace automode::runner {

double thread_cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

BuiltinEvaluator::BuiltinEvaluator(int threads, sim::Model model)
    : threads_(threads < 1 ? 1 : threads), model_(std::move(model)) {}

const sim::Mission& BuiltinEvaluator::mission(const std::string& path) {
  std::lock_guard lock(mutex_);
  auto it = missions_.find(path);
  if (it == missions_.end())
    it = missions_.emplace(path, std::make_unique<sim::Mission>(sim::load_mission(path))).first;
  return *it->second;
}

std::vector<race::Result> BuiltinEvaluator::evaluate(const std::vector<race::Experiment>& batch,
                                                     const Listener& on_result) {
  // Load the missions first, on this thread, so the workers only read them.
  std::vector<const sim::Mission*> missions;
  missions.reserve(batch.size());
  for (const race::Experiment& e : batch) missions.push_back(&mission(e.instance));
  std::vector<race::Result> results(batch.size());

  const auto run_one = [&](std::size_t i) {
    const race::Experiment& e = batch[i];
    fsm::Spec spec;
    try {
      spec = grammar::parse(std::string_view(e.command_line));
    } catch (const Error& error) {
      throw Error(fmt::format("configuration {}: {} (command line: {})", e.configuration_id,
                              error.what(), e.command_line));
    }
    const double started = report_time_ ? thread_cpu_seconds() : 0.0;
    const double score = runner::evaluate(spec, *missions[i], model_, e.seed).score;
    if (report_time_) results[i].time = std::max(thread_cpu_seconds() - started, min_time_);
    // The value target-runner prints, read back as the process evaluator reads it (R's
    // grammar, docs/numbers.md): the same double either way.
    results[i].cost = base::parse_r_as_numeric(format_number(-score)).value_or(-score);
  };
  const auto interrupted = [&](std::size_t done) {
    return race::RaceError(
        fmt::format("interrupted: {} of {} experiments of the step run", done, batch.size()));
  };

  base::ParallelOptions options;
  options.stop = stop_;
  if (on_result) options.on_done = [&](std::size_t i) { on_result(i, results[i]); };
  const std::size_t done = base::parallel_for(batch.size(), threads_, run_one, options);
  if (done < batch.size()) throw interrupted(done);
  return results;
}

}  // namespace automode::runner

#include "runner/builtin_evaluator.hpp"

#include <fmt/format.h>

#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <exception>
#include <thread>

#include "grammar/codec.hpp"
#include "race/error.hpp"
#include "runner/evaluate.hpp"
#include "runner/numbers.hpp"
#include "sim/error.hpp"

namespace automode::runner {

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
    const double score = runner::evaluate(spec, *missions[i], model_, e.seed).score;
    // The value target-runner prints, read back: the same double either way.
    results[i].cost = std::strtod(format_number(-score).c_str(), nullptr);
  };
  const auto stopped = [&] { return stop_ != nullptr && stop_->load(); };
  const auto interrupted = [&](std::size_t done) {
    return race::RaceError(fmt::format("interrupted: {} of {} experiments of the step run", done,
                                       batch.size()));
  };

  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(threads_),
                                                    batch.size());
  if (workers <= 1) {
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (stopped()) throw interrupted(i);
      run_one(i);
      if (on_result) on_result(i, results[i]);
    }
    return results;
  }

  // Workers take indices in order; this thread reports each finished one as it comes.
  std::mutex m;
  std::condition_variable cv;
  std::deque<std::size_t> finished;
  std::size_t next = 0, running = workers;
  bool abort = false;
  std::exception_ptr failure;
  std::vector<std::thread> pool;
  pool.reserve(workers);
  for (std::size_t w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      for (;;) {
        std::size_t i = 0;
        {
          std::lock_guard lock(m);
          if (abort || next >= batch.size() || stopped()) break;
          i = next++;
        }
        try {
          run_one(i);
        } catch (...) {
          std::lock_guard lock(m);
          if (!failure) failure = std::current_exception();
          abort = true;
          break;
        }
        std::lock_guard lock(m);
        finished.push_back(i);
        cv.notify_all();
      }
      std::lock_guard lock(m);
      --running;
      cv.notify_all();
    });
  }
  std::size_t reported = 0;
  std::exception_ptr listener_failure;
  for (;;) {
    std::unique_lock lock(m);
    cv.wait(lock, [&] { return !finished.empty() || running == 0; });
    if (finished.empty() && running == 0) break;
    const std::size_t i = finished.front();
    finished.pop_front();
    lock.unlock();
    if (on_result && !listener_failure) {
      try {
        on_result(i, results[i]);
      } catch (...) {
        listener_failure = std::current_exception();
        std::lock_guard relock(m);
        abort = true;
      }
    }
    ++reported;
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (listener_failure) std::rethrow_exception(listener_failure);
  if (reported < batch.size()) throw interrupted(reported);
  return results;
}

}  // namespace automode::runner

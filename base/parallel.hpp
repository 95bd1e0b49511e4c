#pragma once
// The one parallel loop of the project (the race's builtin evaluator and callback evaluator,
// EvoStick's evolution, the runner's evaluations): runs task(i) for i in [0, n) on up to
// `threads` threads and returns how many indices finished.
//
// The contract, the same for every caller and every thread count:
// - Indices start in increasing order; each runs at most once, and once unless stopped. Which
//   thread runs an index never matters, so a result written to slot i is the same on any
//   thread count.
// - No new index starts once `stop` is set (checked before each start) or once a task or
//   `on_done` threw; the indices already running finish first.
// - `on_done(i)` runs on the calling thread after task(i) finished, in the order the tasks
//   finish (increasing order on one thread), for every finished index, so a caller can stream
//   results (write a journal line, print progress) without locks.
// - After every thread has stopped, the exception of the lowest failing index is rethrown
//   (every lower index had started, so it is the one a loop on one thread would throw); an
//   exception from `on_done` comes after a task's.
#include <atomic>
#include <cstddef>
#include <functional>

namespace automode::base {

struct ParallelOptions {
  const std::atomic<bool>* stop = nullptr;
  std::function<void(std::size_t)> on_done;
};

std::size_t parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& task,
                         const ParallelOptions& options = {});

}  // namespace automode::base

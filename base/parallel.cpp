#include "base/parallel.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace automode::base {

namespace {

std::size_t sequential(std::size_t n, const std::function<void(std::size_t)>& task,
                       const ParallelOptions& options) {
  std::size_t done = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (options.stop != nullptr && options.stop->load()) break;
    task(i);
    ++done;
    if (options.on_done) options.on_done(i);
  }
  return done;
}

}  // namespace

std::size_t parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& task,
                         const ParallelOptions& options) {
  const std::size_t workers = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, threads)));
  if (workers <= 1) return sequential(n, task, options);

  std::mutex m;
  std::condition_variable cv;
  std::deque<std::size_t> finished;  // indices whose task finished, not yet reported
  std::size_t next = 0, running = workers;
  bool abort = false;
  std::size_t failed_index = std::numeric_limits<std::size_t>::max();
  std::exception_ptr failure;

  auto work = [&] {
    for (;;) {
      std::size_t i = 0;
      {
        std::lock_guard lock(m);
        if (abort || next >= n || (options.stop != nullptr && options.stop->load())) break;
        i = next++;
      }
      try {
        task(i);
      } catch (...) {
        std::lock_guard lock(m);
        if (i < failed_index) {
          failed_index = i;
          failure = std::current_exception();
        }
        abort = true;
        continue;  // the loop head sees `abort` and stops
      }
      std::lock_guard lock(m);
      finished.push_back(i);
      cv.notify_all();
    }
    std::lock_guard lock(m);
    --running;
    cv.notify_all();
  };

  std::vector<std::thread> pool;
  pool.reserve(workers);
  for (std::size_t w = 0; w < workers; ++w) pool.emplace_back(work);

  // The calling thread reports finished indices as they come.
  std::size_t done = 0;
  std::exception_ptr listener_failure;
  for (;;) {
    std::unique_lock lock(m);
    cv.wait(lock, [&] { return !finished.empty() || running == 0; });
    if (finished.empty()) break;  // running == 0 and nothing left to report
    const std::size_t i = finished.front();
    finished.pop_front();
    lock.unlock();
    ++done;
    if (options.on_done && !listener_failure) {
      try {
        options.on_done(i);
      } catch (...) {
        listener_failure = std::current_exception();
        std::lock_guard relock(m);
        abort = true;
      }
    }
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (listener_failure) std::rethrow_exception(listener_failure);
  return done;
}

}  // namespace automode::base

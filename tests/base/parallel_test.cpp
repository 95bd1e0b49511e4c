#include "base/parallel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace automode::base {
namespace {

class ParallelFor : public ::testing::TestWithParam<int> {};

TEST_P(ParallelFor, RunsEveryIndexOnceAndReportsEachOnTheCallingThread) {
  const int threads = GetParam();
  std::vector<int> hits(1000, 0);
  std::vector<int> reported(1000, 0);
  const auto caller = std::this_thread::get_id();
  bool all_on_caller = true;
  ParallelOptions options;
  options.on_done = [&](std::size_t i) {
    ++reported[i];
    all_on_caller = all_on_caller && std::this_thread::get_id() == caller;
  };
  EXPECT_EQ(parallel_for(hits.size(), threads, [&](std::size_t i) { ++hits[i]; }, options), 1000u);
  for (std::size_t i = 0; i < hits.size(); ++i) {
    EXPECT_EQ(hits[i], 1) << i;
    EXPECT_EQ(reported[i], 1) << i;
  }
  EXPECT_TRUE(all_on_caller);
}

TEST_P(ParallelFor, NothingToDo) {
  EXPECT_EQ(parallel_for(0, GetParam(), [](std::size_t) { ADD_FAILURE(); }), 0u);
}

TEST_P(ParallelFor, StopLetsRunningTasksFinishAndStartsNoOther) {
  std::atomic<bool> stop{false};
  std::vector<std::atomic<int>> hits(1000);
  ParallelOptions options;
  options.stop = &stop;
  std::size_t reported = 0;
  options.on_done = [&](std::size_t) { ++reported; };
  const std::size_t done = parallel_for(
      hits.size(), GetParam(),
      [&](std::size_t i) {
        ++hits[i];
        if (i == 10) stop.store(true);
      },
      options);
  EXPECT_EQ(done, reported);
  EXPECT_GE(done, 11u);
  EXPECT_LT(done, 1000u);
  std::size_t ran = 0;
  for (auto& h : hits) {
    EXPECT_LE(h.load(), 1);
    ran += static_cast<std::size_t>(h.load());
  }
  EXPECT_EQ(ran, done);  // every task that started finished and was counted
}

TEST_P(ParallelFor, RethrowsTheLowestFailingIndexWhateverTheThreads) {
  // Indices 40.. fail; a loop on one thread throws at 40, and so must every thread count.
  for (int repeat = 0; repeat < 20; ++repeat) {
    try {
      parallel_for(200, GetParam(), [](std::size_t i) {
        if (i >= 40) throw std::runtime_error("index " + std::to_string(i));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "index 40");
    }
  }
}

TEST_P(ParallelFor, ATaskFailureWinsOverAListenerFailure) {
  ParallelOptions options;
  options.on_done = [](std::size_t) { throw std::logic_error("listener"); };
  try {
    parallel_for(50, GetParam(), [](std::size_t i) {
      if (i == 0) throw std::runtime_error("task 0");
    }, options);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 0");
  } catch (const std::logic_error& e) {
    FAIL() << "got the listener's exception first: " << e.what();
  }
}

TEST_P(ParallelFor, AListenerFailureStopsTheLoopAndIsRethrown) {
  // Tasks from index 4 on wait until the listener has thrown (at index 3): by then at most
  // one waiting task per thread has started. After the throw the loop starts no new index
  // once it has caught the exception; in between the other threads run instant tasks, and on
  // a busy machine that window has held over half a million (8 threads on 2 busy cores), so
  // n is large enough that only a loop that does not stop reaches n / 2 (5 * 10^7 instant
  // tasks: seconds, not milliseconds).
  const int threads = GetParam();
  const std::size_t n = 50000000;
  std::atomic<bool> listener_threw{false};
  std::atomic<std::size_t> ran{0};
  ParallelOptions options;
  options.on_done = [&](std::size_t i) {
    if (i != 3) return;
    listener_threw.store(true);
    throw std::logic_error("listener at 3");
  };
  EXPECT_THROW(parallel_for(
                   n, threads,
                   [&](std::size_t i) {
                     ++ran;
                     while (i >= 4 && !listener_threw.load()) std::this_thread::yield();
                   },
                   options),
               std::logic_error);
  EXPECT_GE(ran.load(), 4u);
  if (threads <= 1) {
    EXPECT_EQ(ran.load(), 4u);  // one thread: exactly up to the throw
  }
  EXPECT_LT(ran.load(), n / 2);
}

INSTANTIATE_TEST_SUITE_P(Threads, ParallelFor, ::testing::Values(0, 1, 2, 3, 8),
                         [](const auto& info) { return std::to_string(info.param) + "Threads"; });

}  // namespace
}  // namespace automode::base

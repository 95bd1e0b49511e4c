#include "evostick/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace automode::evostick {
namespace {

TEST(EvostickParallel, EveryIndexOnceOnAnyThreadCount) {
  for (int threads : {0, 1, 2, 7}) {
    std::vector<int> hits(1000, 0);
    EXPECT_TRUE(parallel_for(hits.size(), threads, [&](std::size_t i) { ++hits[i]; }));
    for (int h : hits) EXPECT_EQ(h, 1);
  }
  EXPECT_TRUE(parallel_for(0, 4, [](std::size_t) { FAIL(); }));
}

TEST(EvostickParallel, StopSkipsTheRest) {
  std::atomic<bool> stop{false};
  std::atomic<int> ran{0};
  const bool all = parallel_for(
      1000, 2,
      [&](std::size_t i) {
        ++ran;
        if (i == 10) stop.store(true);
      },
      &stop);
  EXPECT_FALSE(all);
  EXPECT_LT(ran.load(), 1000);
  EXPECT_GE(ran.load(), 11);
}

TEST(EvostickParallel, RethrowsTheLowestFailingIndex) {
  try {
    parallel_for(100, 1, [](std::size_t i) {
      if (i >= 40) throw std::runtime_error("index " + std::to_string(i));
    });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "index 40");
  }
}

}  // namespace
}  // namespace automode::evostick

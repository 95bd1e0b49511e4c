#pragma once
// A minimal parallel loop for EvoStick's evaluations: independent tasks over an index range,
// each writing only its own result slot, so results never depend on the thread count.
#include <atomic>
#include <cstddef>
#include <functional>

namespace automode::evostick {

// Runs body(i) once for every i in [0, n) on `threads` threads (fewer when n is smaller;
// threads < 1 means 1); threads take the indices in increasing order. Returns true when every
// index ran, false when `stop` (if given) was raised: indices not yet started are then
// skipped, those running finish. When a body throws, no further index starts and the
// exception of the lowest index that threw is rethrown once every thread has finished.
bool parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body,
                  const std::atomic<bool>* stop = nullptr);

}  // namespace automode::evostick

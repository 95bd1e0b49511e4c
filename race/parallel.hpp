#pragma once
// A small fork-join pool for one batch: runs task(i) for i in [0, n) on up to `threads`
// threads (the calling thread is one of them). Each index runs exactly once; which thread runs
// it does not matter to the caller, so results written to slot i never depend on the thread
// count. The first exception thrown by a task is rethrown after every thread has stopped.
#include <cstddef>
#include <functional>

namespace automode::race {

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& task);

}  // namespace automode::race

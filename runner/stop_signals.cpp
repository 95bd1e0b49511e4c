#include "runner/stop_signals.hpp"

#include <fmt/format.h>

#include <cstring>

namespace automode::runner {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

// Only lock-free atomics here: this runs in a signal handler.
extern "C" void on_stop_signal(int signal) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal);
  g_stop.store(true);
}

}  // namespace

StopSignals::StopSignals() {
  g_stop.store(false);
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  for (int k = 0; k < 3; ++k) installed_[k] = ::sigaction(kSignals[k], &sa, &old_[k]) == 0;
}

StopSignals::~StopSignals() {
  for (int k = 0; k < 3; ++k)
    if (installed_[k]) ::sigaction(kSignals[k], &old_[k], nullptr);
}

std::atomic<bool>& StopSignals::stop_flag() { return g_stop; }

int StopSignals::received() { return g_signal.load(); }

std::string StopSignals::name(int signal) {
  if (const char* abbrev = sigabbrev_np(signal)) return fmt::format("SIG{}", abbrev);
  return fmt::format("signal {}", signal);
}

}  // namespace automode::runner

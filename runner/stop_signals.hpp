#pragma once
// The signals that ask a long job to stop cleanly: SIGINT (Ctrl-C), SIGTERM (what batch
// schedulers such as Slurm send before killing, and `kill`'s default) and SIGHUP (a closed
// terminal or ssh session). A job that runs target-runners treats all three alike: it kills
// the runners' process groups, keeps what it wrote and says how to resume.
#include <atomic>
#include <csignal>
#include <string>

namespace automode::runner {

// For a long job's lifetime, the first SIGINT, SIGTERM or SIGHUP raises stop_flag() and is
// remembered (received()); SA_RESETHAND lets a second signal of the same kind kill at once.
// The previous handlers come back with the destructor.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  static std::atomic<bool>& stop_flag();
  // The first of the signals received since the guard was made; 0 = none.
  static int received();
  // "SIGINT", "SIGTERM", "SIGHUP" (or "signal N").
  static std::string name(int signal);
  // The exit status of a job stopped by `signal`: 128 + its number, as a shell reports it
  // (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP).
  static int exit_status(int signal) { return 128 + signal; }

 private:
  static constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction old_[3]{};
  bool installed_[3] = {false, false, false};
};

}  // namespace automode::runner

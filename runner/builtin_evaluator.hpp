#pragma once
// The race's in-process evaluator for automode's own PFSMs: each experiment's command line is
// a PFSM string, its instance a mission file. Runs the batch on a thread pool; the cost of an
// experiment is exactly the number `automode target-runner` prints for it (the negated
// score), so a race gives the same result whichever evaluator runs it, and whatever the
// thread count. Results are reported one by one as their runs finish (a StreamingEvaluator),
// so a journal wrapped around it records every finished experiment at once.
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "race/evaluator.hpp"
#include "race/process_evaluator.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"

namespace automode::runner {

class BuiltinEvaluator final : public race::StreamingEvaluator {
 public:
  // threads < 1 means 1. Missions are loaded on first use and kept.
  explicit BuiltinEvaluator(int threads = 1, sim::Model model = sim::reference_model());
  using race::StreamingEvaluator::evaluate;
  // Throws automode::Error for a bad PFSM or mission file (naming the configuration), and
  // race::RaceError("interrupted ...") when the stop flag is raised (checked between runs:
  // the runs in flight finish and are reported first). `on_result` is called on the thread
  // that called evaluate().
  std::vector<race::Result> evaluate(const std::vector<race::Experiment>& batch,
                                     const Listener& on_result) override;

  // When set and raised (e.g. by a SIGINT handler), no new run starts. Must outlive the use.
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }
  // Report each run's CPU time (seconds, raised to min_time) as its time, for irace's maxTime
  // budgets; off by default, so results (and journals) do not depend on the machine's speed.
  void report_cpu_time(double min_time) {
    report_time_ = true;
    min_time_ = min_time;
  }

 private:
  const sim::Mission& mission(const std::string& path);

  int threads_;
  sim::Model model_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<sim::Mission>> missions_;
  const std::atomic<bool>* stop_ = nullptr;
  bool report_time_ = false;
  double min_time_ = 0.0;
};

// CPU seconds the calling thread has used (CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_seconds();

}  // namespace automode::runner

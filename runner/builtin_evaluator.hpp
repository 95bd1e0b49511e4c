#pragma once
// The race's in-process evaluator for automode's own PFSMs: each experiment's command line is
// a PFSM string, its instance a mission file. Runs the batch on a thread pool; the cost of an
// experiment is exactly the number `automode target-runner` prints for it (the negated
// score), so a race gives the same result whichever evaluator runs it, and whatever the
// thread count.
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "race/evaluator.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"

namespace automode::runner {

class BuiltinEvaluator final : public race::Evaluator {
 public:
  // threads < 1 means 1. Missions are loaded on first use and kept.
  explicit BuiltinEvaluator(int threads = 1, sim::Model model = sim::reference_model());
  // Throws automode::Error for a bad PFSM or mission file (naming the configuration).
  std::vector<race::Result> evaluate(const std::vector<race::Experiment>& batch) override;

 private:
  const sim::Mission& mission(const std::string& path);

  int threads_;
  sim::Model model_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<sim::Mission>> missions_;
};

}  // namespace automode::runner

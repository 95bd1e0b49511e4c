#pragma once
// How the race gets costs: it hands an Evaluator a batch of experiments (one race step: every
// alive configuration lacking a result on the current instance/seed pair) and gets one result
// per experiment, in the same order. The race knows nothing of what is being tuned.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "race/parameters.hpp"

namespace automode::race {

struct Experiment {
  int configuration_id = 0;      // irace's configuration ID (1, 2, ...)
  int instance_index = 0;        // irace's IID: 1-based index in the instance list
  std::string instance;          // the instance string (a mission file for automode)
  std::uint32_t seed = 0;        // in [1, 2^31 - 1], as irace draws them
  const Configuration* configuration = nullptr;  // valid during evaluate()
  std::string command_line;      // ParameterSpace::command_line(*configuration)
  // The ID the target-runner is given when it is not the number (irace's --check passes
  // "testConfig1", "testConfig2"); "" = configuration_id.
  std::string configuration_label;
  // The instance ID the target-runner is given when it is not the number (irace names test
  // instances "1t", "2t", ...); "" = instance_index.
  std::string instance_label;
  // The race holds this experiment's result already: only an evaluator that re-evaluates
  // (reevaluates() below) is given such experiments, and it runs no target-runner for them.
  bool known = false;
  // Capping: the time bound irace computed for this run (the BOUND argument); unset = boundMax.
  std::optional<double> bound;
};

// The configuration ID the target-runner gets and messages name: the label when there is one.
inline std::string id_of(const Experiment& e) {
  return e.configuration_label.empty() ? std::to_string(e.configuration_id) : e.configuration_label;
}
// The instance ID (irace's IID) the target-runner gets and messages name: the label when there
// is one.
inline std::string iid_of(const Experiment& e) {
  return e.instance_label.empty() ? std::to_string(e.instance_index) : e.instance_label;
}

struct Result {
  double cost = 0.0;            // minimised; +-Inf rejects the configuration at once
  std::optional<double> time;   // seconds, when the target reports it
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // Evaluates every experiment of the batch (in parallel if the evaluator can); results in
  // batch order, independent of any parallelism. Throws RaceError naming the failed call.
  virtual std::vector<Result> evaluate(const std::vector<Experiment>& batch) = 0;
  // True for irace's targetEvaluator, which scores every alive configuration again on each
  // step's instance: the race then hands over all of them (those it has a result for marked
  // `known`), counts only the others as experiments, and takes every returned cost.
  virtual bool reevaluates() const { return false; }
};

// Any function as an evaluator, run on `threads` threads (1 = sequential).
class CallbackEvaluator final : public Evaluator {
 public:
  using Function = std::function<Result(const Experiment&)>;
  CallbackEvaluator(Function f, int threads = 1);
  std::vector<Result> evaluate(const std::vector<Experiment>& batch) override;

 private:
  Function f_;
  int threads_;
};

}  // namespace automode::race

#pragma once
// fsm::Machine: runs one robot's PFSM as a sim::Controller (docs/modules.md).
// Each step: on entering a state, reset its behaviour; run the behaviour (its wheels are
// sent this step); on the entry step test nothing, otherwise try the outgoing transitions
// in a random order drawn from the robot's stream and take the first that fires.
#include <memory>
#include <vector>

#include "fsm/registry.hpp"
#include "fsm/spec.hpp"
#include "sim/controller.hpp"
#include "sim/robot_data.hpp"

namespace automode::fsm {

class Machine final : public sim::Controller {
 public:
  // `spec` must be valid (as grammar::parse returns it).
  Machine(const Spec& spec, const sim::Model& model);

  void reset(sim::Rng& rng) override;
  sim::Wheels step(const sim::Readings& readings, sim::Rng& rng) override;
  // The current state's behaviour and conditions, and every sensor some state reads
  // through a window.
  sim::SensorMask needs() const override { return needs_[static_cast<std::size_t>(current_)]; }

  int current_state() const { return current_; }
  const sim::RobotData& data() const { return data_; }

 private:
  struct Edge {
    int target;
    std::unique_ptr<Condition> condition;
  };
  struct Node {
    std::unique_ptr<Behaviour> behaviour;
    std::vector<Edge> edges;
  };

  std::vector<Node> nodes_;
  std::vector<sim::SensorMask> needs_;  // per state
  sim::RobotData data_;
  int current_ = 0;
  bool entering_ = true;
};

// A factory that gives every robot its own Machine of `spec` (copied in).
sim::ControllerFactory machine_factory(const Spec& spec);

}  // namespace automode::fsm

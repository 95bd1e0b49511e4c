#pragma once
// fsm::Spec: a probabilistic finite-state machine as a plain value. States hold a
// behaviour (id and parameters), transitions a target state and a condition (id and
// parameters). Ids and parameter meanings are those of the module registry
// (fsm/registry.hpp); parameters are stored in the order the registry lists them.
#include <vector>

namespace automode::fsm {

struct Module {
  int id = 0;
  std::vector<double> params;  // registry order; integers are stored as exact doubles
  friend bool operator==(const Module&, const Module&) = default;
};

struct Transition {
  int target = 0;  // absolute index of the target state, never the state's own index
  Module condition;
  friend bool operator==(const Transition&, const Transition&) = default;
};

struct State {
  Module behaviour;
  std::vector<Transition> transitions;
  friend bool operator==(const State&, const State&) = default;
};

struct Spec {
  std::vector<State> states;  // state 0 is initial
  friend bool operator==(const Spec&, const Spec&) = default;
};

// The string's target index T (an index into the other states, in increasing order) of
// the absolute target `target` from state `from`, and back.
inline int target_to_index(int from, int target) { return target < from ? target : target - 1; }
inline int index_to_target(int from, int index) { return index < from ? index : index + 1; }

}  // namespace automode::fsm

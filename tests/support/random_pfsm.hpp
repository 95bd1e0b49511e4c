#pragma once
// A uniformly drawn valid PFSM for tests that sweep many machines: 1-4 states, 0-4
// transitions each, parameters uniform in the registry's ranges (integers rounded).
#include <cmath>
#include <cstdint>
#include <vector>

#include "fsm/registry.hpp"
#include "fsm/spec.hpp"
#include "sim/rng.hpp"

namespace automode::testing {

inline fsm::Spec random_spec(sim::Rng& rng) {
  auto draw = [&](const std::vector<fsm::ParamInfo>& infos) {
    std::vector<double> params;
    for (const fsm::ParamInfo& p : infos) {
      double v = p.lo + (p.hi - p.lo) * rng.uniform();
      if (p.type == fsm::ParamType::kInteger) v = std::round(v);
      params.push_back(v);
    }
    return params;
  };
  const auto& behaviours = fsm::behaviours();
  const auto& conditions = fsm::conditions();
  fsm::Spec spec;
  const int states = 1 + static_cast<int>(rng.uniform_int(4));
  for (int s = 0; s < states; ++s) {
    fsm::State state;
    const auto& b = behaviours[rng.uniform_int(static_cast<std::uint32_t>(behaviours.size()))];
    state.behaviour = {b.id, draw(b.params)};
    const int edges = states == 1 ? 0 : static_cast<int>(rng.uniform_int(5));
    for (int e = 0; e < edges; ++e) {
      int target = static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(states - 1)));
      if (target >= s) ++target;
      const auto& c = conditions[rng.uniform_int(static_cast<std::uint32_t>(conditions.size()))];
      state.transitions.push_back({target, {c.id, draw(c.params)}});
    }
    spec.states.push_back(std::move(state));
  }
  return spec;
}

}  // namespace automode::testing

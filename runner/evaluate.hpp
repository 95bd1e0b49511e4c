#pragma once
// Evaluating a PFSM on a mission: what `automode run`, `target-runner` and the builtin
// evaluator of the race share.
#include <cstdint>
#include <string>
#include <vector>

#include "fsm/spec.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/world.hpp"

namespace automode::runner {

// One seeded run of `spec` on `mission`; the score as the command line prints it.
sim::RunResult evaluate(const fsm::Spec& spec, const sim::Mission& mission, const sim::Model& model,
                        std::uint32_t seed, const sim::RunOptions& options = {});

// Loads the model file (the reference model when `path` is empty).
sim::Model load_model_or_reference(const std::string& path);

}  // namespace automode::runner

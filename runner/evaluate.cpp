#include "runner/evaluate.hpp"

#include "fsm/machine.hpp"

namespace automode::runner {

sim::RunResult evaluate(const fsm::Spec& spec, const sim::Mission& mission, const sim::Model& model,
                        std::uint32_t seed, const sim::RunOptions& options) {
  return sim::run(mission, model, fsm::machine_factory(spec), seed, options);
}

sim::Model load_model_or_reference(const std::string& path) {
  return path.empty() ? sim::reference_model() : sim::load_model(path);
}

}  // namespace automode::runner

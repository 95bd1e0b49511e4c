#pragma once
// Per-step probes of a PFSM run (docs/fidelity.md, "Probes"): the same columns the
// instrumented reference stack writes, so the two sides' time series can be laid over each
// other (scripts/fidelity-probes, scripts/plot-probes).
#include <cstdint>
#include <string>

#include "fsm/spec.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"

namespace automode::runner {

// The CSV header, one line without the newline.
const char* probe_header();

struct ProbedRun {
  std::string csv;  // header and one row per control step 1..steps
  double score = 0.0;
};

// Runs `spec` once with every sensor computed every step (bit-identical to the default
// run, docs/model.md "Sensing on demand") and records the probes after each tick.
ProbedRun probe_run(const fsm::Spec& spec, const sim::Mission& mission, const sim::Model& model,
                    std::uint32_t seed);

}  // namespace automode::runner

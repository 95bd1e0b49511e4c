#pragma once
// Run traces as JSON (docs/trace.md): the mission's geometry, the controller and every
// robot's pose, wheels, PFSM state, carried item and received messages per control step,
// in integer quanta; what `automode view` turns into a page.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evostick/genome.hpp"
#include "fsm/spec.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/readings.hpp"

namespace automode::runner {

inline constexpr double kPositionQuantum = 1e-4;  // m
inline constexpr double kAngleQuantum = 1e-3;     // rad
inline constexpr double kWheelQuantum = 1e-3;     // m/s

struct TracedRun {
  nlohmann::json trace;  // the document of docs/trace.md
  double score = 0.0;    // as `automode run` prints it
};

// Runs `spec` (or the EvoStick genome) once with every sensor computed every step, which
// gives the same run as the default (docs/model.md, "Sensing on demand"), and records it.
TracedRun trace_pfsm(const fsm::Spec& spec, const sim::Mission& mission, const sim::Model& model,
                     std::uint32_t seed);
TracedRun trace_genome(const evostick::Genome& genome, const sim::Mission& mission,
                       const sim::Model& model, std::uint32_t seed);

// A trace decoded back into metres, radians and m/s (tests, `automode view` checks).
struct DecodedTrace {
  int steps = 0, robots = 0;
  // [frame][robot], frames 0..steps.
  std::vector<std::vector<sim::Pose>> poses;
  std::vector<std::vector<sim::Wheels>> wheels;
  std::vector<std::vector<int>> states;                 // empty for EvoStick
  std::vector<std::vector<bool>> carrying;              // empty unless foraging
  std::vector<std::vector<std::vector<int>>> received;  // sender ids, ascending
  std::vector<double> score;
};

// Checks `trace` against docs/trace.md and decodes it; throws Error naming the first key
// that is missing or wrong ("trace: frames.x: expected 24020 integers, got 12").
DecodedTrace decode_trace(const nlohmann::json& trace);

// Parses the text of a trace file (JSON) and checks it as decode_trace does; `what` names
// the file in errors.
nlohmann::json parse_trace(const std::string& text, const std::string& what);

}  // namespace automode::runner

#pragma once
// `automode view`: one self-contained HTML page that plays a run back (docs/trace.md), from
// a trace file or from a run it simulates itself (a PFSM after --fsm-config, or --genome).
#include <cstdint>
#include <string>
#include <vector>

namespace automode::runner {

// Runs the command with the arguments after "view"; throws Error on bad input.
int cmd_view(const std::vector<std::string>& args);

// Whether `path` names a JSON trace (it ends in ".json"); other --trace paths are CSV.
bool is_json_path(const std::string& path);

// Writes the trace of `run ... --trace FILE.json` (a PFSM) or `evostick run --trace` (a
// genome file) and returns the run's score.
double write_pfsm_trace(const std::vector<std::string>& pfsm_tokens, const std::string& mission,
                        const std::string& model, std::uint32_t seed, const std::string& path);
double write_genome_trace(const std::string& genome, const std::string& mission,
                          const std::string& model, std::uint32_t seed, const std::string& path);

}  // namespace automode::runner

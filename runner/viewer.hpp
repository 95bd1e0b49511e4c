#pragma once
// The viewer page (docs/trace.md, "The viewer"): runner/viewer/viewer.html with a trace
// inlined, one self-contained HTML file that needs no network.
#include <nlohmann/json.hpp>
#include <string>

namespace automode::runner {

// The trace as the JSON text of a trace file (compact, UTF-8; invalid UTF-8 in names is
// replaced, not an error).
std::string trace_text(const nlohmann::json& trace);

// The page showing `trace` (checked by decode_trace before).
std::string viewer_page(const nlohmann::json& trace);

}  // namespace automode::runner

#pragma once
// SVG drawings of PFSMs through Graphviz's `dot` (docs/trace.md, "Colours": the states in
// their behaviour's colour, as in the viewer).
#include <string>

namespace automode::runner {

// Lays `dot_text` out with `dot -Tsvg` (found on PATH) and returns the SVG; throws Error when
// `dot` is missing ("Graphviz's dot is not installed ...") or fails (its first error line).
std::string dot_to_svg(const std::string& dot_text);

}  // namespace automode::runner

#include "runner/viewer.hpp"

#include <string_view>

#include "sim/error.hpp"

namespace automode::runner {

extern const char kViewerTemplate[];  // generated from runner/viewer/viewer.html

namespace {
constexpr std::string_view kPlaceholder = "/*AUTOMODE_TRACE*/";
}

std::string trace_text(const nlohmann::json& trace) {
  return trace.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string viewer_page(const nlohmann::json& trace) {
  const std::string_view page(kViewerTemplate);
  const std::size_t at = page.find(kPlaceholder);
  if (at == std::string_view::npos || page.find(kPlaceholder, at + 1) != std::string_view::npos)
    throw Error("view: the built-in viewer page has no single trace placeholder");
  // Inside <script type="application/json">, "</script" ends the element and "<!--" changes
  // how the parser looks for that end: no '<' at all, as JSON's "\u003c" (only strings hold
  // one).
  const std::string json = trace_text(trace);
  std::string escaped;
  escaped.reserve(json.size());
  for (char c : json) {
    if (c == '<') {
      escaped += "\\u003c";
    } else {
      escaped.push_back(c);
    }
  }
  std::string out;
  out.reserve(page.size() + escaped.size());
  out.append(page.substr(0, at));
  out.append(escaped);
  out.append(page.substr(at + kPlaceholder.size()));
  return out;
}

}  // namespace automode::runner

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
  // Inside <script type="application/json">, "</" could end the element: JSON allows "<\/".
  const std::string json = trace_text(trace);
  std::string escaped;
  escaped.reserve(json.size());
  for (std::size_t k = 0; k < json.size(); ++k) {
    escaped.push_back(json[k]);
    if (json[k] == '<' && k + 1 < json.size() && json[k + 1] == '/') escaped.push_back('\\');
  }
  std::string out;
  out.reserve(page.size() + escaped.size());
  out.append(page.substr(0, at));
  out.append(escaped);
  out.append(page.substr(at + kPlaceholder.size()));
  return out;
}

}  // namespace automode::runner

#include "fsm/dot.hpp"

#include <fmt/format.h>

#include <sstream>

#include "fsm/registry.hpp"

namespace automode::fsm {

namespace {

template <typename Info>
std::string module_label(const Info& info, const Module& m) {
  std::string out(info.label);
  for (std::size_t k = 0; k < info.params.size(); ++k) {
    out += fmt::format("\n{} = {}", info.params[k].symbol, m.params[k]);
  }
  return out;
}

// A label as a DOT string body: quotes and backslashes escaped, lines as "\n".
std::string dot_text(const std::string& label) {
  std::string out;
  for (char c : label) {
    if (c == '\n') {
      out += "\\n";
    } else {
      if (c == '"' || c == '\\') out.push_back('\\');
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace

std::string state_label(const Spec& spec, int state) {
  const Module& b = spec.states[static_cast<std::size_t>(state)].behaviour;
  return fmt::format("S{}: {}", state,
                     module_label(behaviours()[static_cast<std::size_t>(b.id)], b));
}

std::string condition_label(const Module& condition) {
  return module_label(conditions()[static_cast<std::size_t>(condition.id)], condition);
}

std::string to_dot(const Spec& spec) {
  std::ostringstream out;
  out << "digraph pfsm {\n  rankdir=LR;\n  node [shape=circle, fontsize=10, style=filled];\n"
      << "  edge [fontsize=9];\n";
  for (std::size_t i = 0; i < spec.states.size(); ++i) {
    const std::string_view colour =
        behaviours()[static_cast<std::size_t>(spec.states[i].behaviour.id)].colour;
    // The outline in the behaviour's colour, the fill in the same colour at a quarter
    // opacity (black text stays readable on every colour).
    out << fmt::format("  s{} [label=\"{}\", color=\"{}\", fillcolor=\"{}40\", penwidth=2{}];\n", i,
                       dot_text(state_label(spec, static_cast<int>(i))), colour, colour,
                       i == 0 ? ", shape=doublecircle" : "");
  }
  for (std::size_t i = 0; i < spec.states.size(); ++i) {
    for (const Transition& t : spec.states[i].transitions) {
      out << fmt::format("  s{} -> s{} [label=\"{}\"];\n", i, t.target,
                         dot_text(condition_label(t.condition)));
    }
  }
  out << "}\n";
  return out.str();
}

}  // namespace automode::fsm

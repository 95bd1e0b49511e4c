#include "fsm/dot.hpp"

#include <sstream>

#include <fmt/format.h>

#include "fsm/registry.hpp"

namespace automode::fsm {

namespace {

template <typename Info>
std::string label(const Info& info, const Module& m) {
  std::string out(info.label);
  for (std::size_t k = 0; k < info.params.size(); ++k) {
    out += fmt::format("\\n{} = {}", info.params[k].symbol, m.params[k]);
  }
  return out;
}

}  // namespace

std::string to_dot(const Spec& spec) {
  std::ostringstream out;
  out << "digraph pfsm {\n  rankdir=LR;\n  node [shape=circle, fontsize=10];\n"
      << "  edge [fontsize=9];\n";
  for (std::size_t i = 0; i < spec.states.size(); ++i) {
    const Module& b = spec.states[i].behaviour;
    out << fmt::format("  s{} [label=\"S{}: {}\"{}];\n", i, i,
                       label(behaviours()[static_cast<std::size_t>(b.id)], b),
                       i == 0 ? ", shape=doublecircle" : "");
  }
  for (std::size_t i = 0; i < spec.states.size(); ++i) {
    for (const Transition& t : spec.states[i].transitions) {
      const Module& c = t.condition;
      out << fmt::format("  s{} -> s{} [label=\"{}\"];\n", i, t.target,
                         label(conditions()[static_cast<std::size_t>(c.id)], c));
    }
  }
  out << "}\n";
  return out.str();
}

}  // namespace automode::fsm

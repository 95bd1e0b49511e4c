#include "grammar/irace_parameters.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <vector>

#include "fsm/registry.hpp"
#include "sim/error.hpp"

namespace automode::grammar {

namespace {

// The PFSM string allows at most 4 states and 4 transitions per state (docs/grammar.md), so a
// larger space would produce configurations that grammar::parse rejects.
constexpr int kMaxStates = 4;
constexpr int kMaxTransitions = 4;

struct Line {
  std::string name;
  std::string switch_;  // with its quotes
  std::string type;
  std::string domain;
  std::string condition;  // without the leading "| "; empty if unconditional
};

// One irace parameter per irace name: the modules sharing an irace name (the floors and
// fixed probability all call β "P") become one parameter active for all their ids.
struct ParamGroup {
  fsm::ParamInfo info;
  std::vector<int> ids;
};

template <typename Table>
std::vector<ParamGroup> group_params(const Table& table) {
  std::vector<ParamGroup> groups;
  for (const auto& module : table) {
    for (const fsm::ParamInfo& p : module.params) {
      auto it = std::find_if(groups.begin(), groups.end(), [&](const ParamGroup& g) {
        return g.info.irace_name == p.irace_name;
      });
      if (it == groups.end()) {
        groups.push_back({p, {module.id}});
        continue;
      }
      const fsm::ParamInfo& q = it->info;
      if (q.key != p.key || q.type != p.type || q.lo != p.lo || q.hi != p.hi) {
        throw Error(fmt::format("registry: irace parameter {} has different definitions in {}",
                                p.irace_name, module.name));
      }
      it->ids.push_back(module.id);
    }
  }
  return groups;
}

template <typename Table>
std::string id_domain(const Table& table) {
  std::vector<int> ids;
  for (const auto& module : table) ids.push_back(module.id);
  return fmt::format("({})", fmt::join(ids, ","));
}

std::string active_for(const std::string& parameter, const std::vector<int>& ids) {
  if (ids.size() == 1) return fmt::format("as.numeric({}) == {}", parameter, ids[0]);
  return fmt::format("as.numeric({}) %in% c({})", parameter, fmt::join(ids, ","));
}

Line numeric(std::string name, std::string switch_, const fsm::ParamInfo& info,
             std::string condition) {
  const bool integer = info.type == fsm::ParamType::kInteger;
  return {std::move(name), std::move(switch_), integer ? "i" : "r",
          fmt::format("({},{})", info.lo, info.hi), std::move(condition)};
}

// irace 3.5 rejects a numeric parameter with equal bounds: a count that can only be 1
// becomes a fixed categorical, which as.numeric() in the conditions reads the same way.
Line count(std::string name, std::string switch_, int lo, int hi, std::string condition) {
  if (lo == hi)
    return {std::move(name), std::move(switch_), "c", fmt::format("({})", lo),
            std::move(condition)};
  return {std::move(name), std::move(switch_), "i", fmt::format("({},{})", lo, hi),
          std::move(condition)};
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

std::string irace_parameters(int max_states, int max_transitions) {
  if (max_states < 1 || max_states > kMaxStates) {
    throw Error(fmt::format("--states {} out of range [1, {}]", max_states, kMaxStates));
  }
  if (max_transitions < 1 || max_transitions > kMaxTransitions) {
    throw Error(
        fmt::format("--transitions {} out of range [1, {}]", max_transitions, kMaxTransitions));
  }
  const auto& behaviours = fsm::behaviours();
  const auto& conditions = fsm::conditions();
  const std::vector<ParamGroup> behaviour_params = group_params(behaviours);
  const std::vector<ParamGroup> condition_params = group_params(conditions);

  std::vector<Line> lines;
  lines.push_back(count("NumStates", quoted("--nstates "), 1, max_states, ""));
  for (int i = 0; i < max_states; ++i) {
    const std::string s = fmt::format("S{}", i);
    lines.push_back({s, quoted(fmt::format("--s{} ", i)), "c", id_domain(behaviours),
                     fmt::format("as.numeric(NumStates) > {}", i)});
    for (const ParamGroup& g : behaviour_params) {
      lines.push_back(numeric(fmt::format("{}{}", g.info.irace_name, i),
                              quoted(fmt::format("--{}{} ", g.info.key, i)), g.info,
                              active_for(s, g.ids)));
    }
    // A one-state machine has no transitions: state 0 needs NumStates > 1.
    if (max_states == 1) continue;
    const std::string k = fmt::format("NumConnections{}", i);
    lines.push_back(count(k, quoted(fmt::format("--n{} ", i)), 1, max_transitions,
                          fmt::format("as.numeric(NumStates) > {}", std::max(i, 1))));
    for (int j = 0; j < max_transitions; ++j) {
      const std::string c = fmt::format("C{}x{}", i, j);
      const std::string has = fmt::format("as.numeric({}) > {}", k, j);
      // The target is an index into the other states (docs/grammar.md): a dependent domain.
      lines.push_back({fmt::format("N{}x{}", i, j), quoted(fmt::format("--n{}x{} ", i, j)), "i",
                       "(0,\"NumStates-2\")", has});
      lines.push_back({c, quoted(fmt::format("--c{}x{} ", i, j)), "c", id_domain(conditions), has});
      for (const ParamGroup& g : condition_params) {
        lines.push_back(numeric(fmt::format("{}{}x{}", g.info.irace_name, i, j),
                                quoted(fmt::format("--{}{}x{} ", g.info.key, i, j)), g.info,
                                active_for(c, g.ids)));
      }
    }
  }

  std::size_t name_width = 0, switch_width = 0, domain_width = 0;
  for (const Line& l : lines) {
    name_width = std::max(name_width, l.name.size());
    switch_width = std::max(switch_width, l.switch_.size());
    domain_width = std::max(domain_width, l.domain.size());
  }

  std::string out;
  auto it = std::back_inserter(out);
  fmt::format_to(it,
                 "# AutoMoDe-Vanilla design space for irace 3.5: at most {} states, at most {} "
                 "outgoing transitions\n"
                 "# per state. Generated from the module registry (fsm/registry.cpp) by\n"
                 "# `automode grammar --states {} --transitions {}`: do not edit by hand.\n",
                 max_states, max_transitions, max_states, max_transitions);
  std::vector<std::string> names;
  for (const auto& b : behaviours) names.push_back(fmt::format("{} {}", b.id, b.name));
  fmt::format_to(it, "# Behaviours (--sI): {}.\n", fmt::join(names, ", "));
  names.clear();
  for (const auto& c : conditions) names.push_back(fmt::format("{} {}", c.id, c.name));
  fmt::format_to(it, "# Conditions (--cIxJ): {}.\n", fmt::join(names, ", "));
  names.clear();
  for (const auto* groups : {&behaviour_params, &condition_params}) {
    for (const ParamGroup& g : *groups) {
      names.push_back(fmt::format("{} {}", g.info.irace_name, g.info.symbol));
    }
  }
  fmt::format_to(it, "# Module parameters: {}.\n", fmt::join(names, ", "));
  fmt::format_to(it,
                 "# A transition target --nIxJ T is the T-th of the other states in increasing "
                 "order, so T is in\n"
                 "# 0..NumStates-2: the irace 3.5 dependent domain (0,\"NumStates-2\") replaces "
                 "the dependencyFile\n"
                 "# of ARGoS3-AutoMoDe's grammar.\n");
  for (const Line& l : lines) {
    std::string line = fmt::format("{:<{}} {:<{}} {} {:<{}}", l.name, name_width + 1, l.switch_,
                                   switch_width, l.type, l.domain, domain_width);
    if (!l.condition.empty()) {
      line += " | " + l.condition;
    } else {
      line.erase(line.find_last_not_of(' ') + 1);
    }
    out += line;
    out += '\n';
  }
  return out;
}

}  // namespace automode::grammar

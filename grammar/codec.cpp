#include "grammar/codec.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <iterator>
#include <optional>
#include <set>
#include <system_error>

#include "base/numbers.hpp"
#include "fsm/registry.hpp"
#include "sim/error.hpp"

namespace automode::grammar {

namespace {

// Limits of the PFSM string (docs/grammar.md, "Tokens").
constexpr int kMaxStates = 4;
constexpr int kMaxTransitions = 4;

enum class Kind {
  kNumStates,       // --nstates
  kBehaviour,       // --sI
  kBehaviourParam,  // --<key>I
  kNumTransitions,  // --nI
  kTarget,          // --nIxJ
  kCondition,       // --cIxJ
  kConditionParam,  // --<key>IxJ
};

struct Entry {
  std::string_view token;  // the key as written, e.g. "--rwm0"
  std::string_view value;
  Kind kind;
  std::string_view stem;  // "rwm", "p", ...; empty for structural keys
  int state = -1;
  int transition = -1;
};

[[noreturn]] void fail(const std::string& message) { throw Error(message); }

bool is_key_of(std::string_view stem, const std::vector<fsm::ParamInfo>& params) {
  for (const auto& p : params) {
    if (p.key == stem) return true;
  }
  return false;
}

template <typename Table>
bool is_param_key(std::string_view stem, const Table& table) {
  for (const auto& module : table) {
    if (is_key_of(stem, module.params)) return true;
  }
  return false;
}

// Reads a canonical decimal index ("0", "12"; no sign, no leading zero) at the front of
// `text`, consuming it.
std::optional<int> take_index(std::string_view& text) {
  std::size_t n = 0;
  while (n < text.size() && text[n] >= '0' && text[n] <= '9') ++n;
  const auto index = base::parse_integer(text.substr(0, n), base::Grammar::kOurs, 0,
                                         std::numeric_limits<int>::max(), "",
                                         /*negative_allowed=*/false);
  if (!index) return std::nullopt;
  text.remove_prefix(n);
  return static_cast<int>(index.value);
}

// Recognises a key token; nullopt if it is not one of the grammar's keys.
std::optional<Entry> classify(std::string_view token) {
  if (!token.starts_with("--")) return std::nullopt;
  std::string_view rest = token.substr(2);
  Entry e{token, {}, Kind::kNumStates, {}, -1, -1};
  if (rest == "nstates") return e;

  std::size_t n = 0;
  while (n < rest.size() && rest[n] >= 'a' && rest[n] <= 'z') ++n;
  const std::string_view stem = rest.substr(0, n);
  rest.remove_prefix(n);
  if (stem.empty()) return std::nullopt;
  const auto state = take_index(rest);
  if (!state) return std::nullopt;
  e.state = *state;
  if (rest.empty()) {
    if (stem == "s") {
      e.kind = Kind::kBehaviour;
    } else if (stem == "n") {
      e.kind = Kind::kNumTransitions;
    } else if (is_param_key(stem, fsm::behaviours())) {
      e.kind = Kind::kBehaviourParam;
      e.stem = stem;
    } else {
      return std::nullopt;
    }
    return e;
  }
  if (rest.front() != 'x') return std::nullopt;
  rest.remove_prefix(1);
  const auto transition = take_index(rest);
  if (!transition || !rest.empty()) return std::nullopt;
  e.transition = *transition;
  if (stem == "n") {
    e.kind = Kind::kTarget;
  } else if (stem == "c") {
    e.kind = Kind::kCondition;
  } else if (is_param_key(stem, fsm::conditions())) {
    e.kind = Kind::kConditionParam;
    e.stem = stem;
  } else {
    return std::nullopt;
  }
  return e;
}

// Numbers follow our grammar (docs/numbers.md), with base/numbers.hpp's messages. Integers
// as irace prints them ("7"; "7.0", "1e1", "+7", "07" and "-0" are rejected). `note` is
// appended to an out-of-range message.
int parse_integer(std::string_view key, std::string_view text, double lo, double hi,
                  std::string_view note = {}) {
  const auto r = base::parse_integer(text, base::Grammar::kOurs, static_cast<std::int64_t>(lo),
                                     static_cast<std::int64_t>(hi), key);
  if (!r) fail(base::is_our_integer(text, true) ? r.error + std::string(note) : r.error);
  return static_cast<int>(r.value);
}

// Reals: "0.5", "3", "1e-04"; ".5", "1.", "0x10", "inf" and "nan" are rejected. -0 reads as 0,
// so equal strings give equal specs.
double parse_real(std::string_view key, std::string_view text, double lo, double hi) {
  const auto r = base::parse_real(text, base::Grammar::kOurs, lo, hi, key);
  if (!r) fail(r.error);
  return r.value;
}

double parse_param(const Entry& e, const fsm::ParamInfo& info) {
  if (info.type == fsm::ParamType::kInteger) {
    return parse_integer(e.token, e.value, info.lo, info.hi);
  }
  return parse_real(e.token, e.value, info.lo, info.hi);
}

// "a", "a or b", "a, b or c": the modules of `table` that take parameter `stem`.
template <typename Table>
std::string owners(std::string_view stem, const Table& table) {
  std::vector<std::string_view> names;
  for (const auto& module : table) {
    if (is_key_of(stem, module.params)) names.push_back(module.name);
  }
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

class Parser {
 public:
  explicit Parser(std::span<const std::string> tokens) { read_entries(tokens); }

  fsm::Spec run() {
    const Entry* nstates = find(Kind::kNumStates, {}, -1, -1);
    if (!nstates) fail("missing --nstates");
    num_states_ = parse_integer(nstates->token, nstates->value, 1, kMaxStates);
    for (const Entry& e : entries_) {
      if (e.state >= num_states_) {
        fail(fmt::format("{}: state {} does not exist (--nstates {})", e.token, e.state,
                         num_states_));
      }
    }
    fsm::Spec spec;
    for (int i = 0; i < num_states_; ++i) spec.states.push_back(parse_state(i));
    return spec;
  }

 private:
  void read_entries(std::span<const std::string> tokens) {
    std::size_t i = 0;
    if (!tokens.empty() && tokens[0] == "--fsm-config") i = 1;
    std::set<std::string_view> seen;
    for (; i < tokens.size(); i += 2) {
      auto entry = classify(tokens[i]);
      if (!entry) fail(fmt::format("{}: unknown token", base::one_line(tokens[i])));
      if (i + 1 >= tokens.size() || tokens[i + 1].starts_with("--")) {
        fail(fmt::format("{}: missing value", tokens[i]));
      }
      if (!seen.insert(entry->token).second) fail(fmt::format("{} given twice", tokens[i]));
      entry->value = tokens[i + 1];
      entries_.push_back(*entry);
    }
  }

  const Entry* find(Kind kind, std::string_view stem, int state, int transition) const {
    for (const Entry& e : entries_) {
      if (e.kind == kind && e.stem == stem && e.state == state && e.transition == transition) {
        return &e;
      }
    }
    return nullptr;
  }

  fsm::State parse_state(int i) {
    fsm::State state;
    const Entry* s = find(Kind::kBehaviour, {}, i, -1);
    if (!s) fail(fmt::format("missing --s{}", i));
    const auto& table = fsm::behaviours();
    const int id = parse_integer(s->token, s->value, 0, static_cast<double>(table.size()) - 1);
    const fsm::BehaviourInfo& info = table[static_cast<std::size_t>(id)];
    state.behaviour.id = id;
    for (const Entry& e : entries_) {
      if (e.kind == Kind::kBehaviourParam && e.state == i && !is_key_of(e.stem, info.params)) {
        fail(fmt::format("{}: parameter of {}, but state {} is {}", e.token, owners(e.stem, table),
                         i, info.name));
      }
    }
    for (const fsm::ParamInfo& p : info.params) {
      const Entry* e = find(Kind::kBehaviourParam, p.key, i, -1);
      if (!e) fail(fmt::format("missing --{}{} (state {} is {})", p.key, i, i, info.name));
      state.behaviour.params.push_back(parse_param(*e, p));
    }

    // Absent or 0: no transitions (the grammar requires --nI when N > 1; tolerated).
    const Entry* n = find(Kind::kNumTransitions, {}, i, -1);
    const int count = n ? parse_integer(n->token, n->value, 0, kMaxTransitions) : 0;
    if (count > 0 && num_states_ == 1) {
      fail(fmt::format("{}: state {} cannot have transitions (--nstates 1)", n->token, i));
    }
    for (const Entry& e : entries_) {
      if (e.state == i && e.transition >= count) {
        fail(fmt::format("{}: transition {} does not exist ({})", e.token, e.transition,
                         n ? fmt::format("--n{} {}", i, count) : fmt::format("no --n{}", i)));
      }
    }
    for (int j = 0; j < count; ++j) state.transitions.push_back(parse_transition(i, j));
    return state;
  }

  fsm::Transition parse_transition(int i, int j) {
    fsm::Transition transition;
    const Entry* n = find(Kind::kTarget, {}, i, j);
    if (!n) fail(fmt::format("missing --n{}x{}", i, j));
    const int index = parse_integer(n->token, n->value, 0, num_states_ - 2,
                                    fmt::format(" (--nstates {})", num_states_));
    transition.target = fsm::index_to_target(i, index);

    const Entry* c = find(Kind::kCondition, {}, i, j);
    if (!c) fail(fmt::format("missing --c{}x{}", i, j));
    const auto& table = fsm::conditions();
    const int id = parse_integer(c->token, c->value, 0, static_cast<double>(table.size()) - 1);
    const fsm::ConditionInfo& info = table[static_cast<std::size_t>(id)];
    transition.condition.id = id;
    for (const Entry& e : entries_) {
      if (e.kind == Kind::kConditionParam && e.state == i && e.transition == j &&
          !is_key_of(e.stem, info.params)) {
        fail(fmt::format("{}: parameter of {}, but transition {}x{} is {}", e.token,
                         owners(e.stem, table), i, j, info.name));
      }
    }
    for (const fsm::ParamInfo& p : info.params) {
      const Entry* e = find(Kind::kConditionParam, p.key, i, j);
      if (!e) {
        fail(fmt::format("missing --{}{}x{} (transition {}x{} is {})", p.key, i, j, i, j,
                         info.name));
      }
      transition.condition.params.push_back(parse_param(*e, p));
    }
    return transition;
  }

  std::vector<Entry> entries_;  // in token order
  int num_states_ = 0;
};

template <typename Info>
const Info& module_info(const std::vector<Info>& table, const fsm::Module& module,
                        std::string_view what) {
  if (module.id < 0 || static_cast<std::size_t>(module.id) >= table.size()) {
    fail(fmt::format("format: {} id {} does not exist", what, module.id));
  }
  const Info& info = table[static_cast<std::size_t>(module.id)];
  if (module.params.size() != info.params.size()) {
    fail(fmt::format("format: {} {} takes {} parameters, not {}", what, info.name,
                     info.params.size(), module.params.size()));
  }
  return info;
}

}  // namespace

fsm::Spec parse(std::span<const std::string> tokens) { return Parser(tokens).run(); }

fsm::Spec parse(std::string_view text) {
  const std::vector<std::string> tokens = split(text);
  return parse(std::span<const std::string>(tokens));
}

std::string format(const fsm::Spec& spec) {
  std::string out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "--nstates {}", spec.states.size());
  for (std::size_t i = 0; i < spec.states.size(); ++i) {
    const fsm::State& state = spec.states[i];
    const auto& b = module_info(fsm::behaviours(), state.behaviour, "behaviour");
    fmt::format_to(it, " --s{} {}", i, state.behaviour.id);
    for (std::size_t k = 0; k < b.params.size(); ++k) {
      fmt::format_to(it, " --{}{} {}", b.params[k].key, i, state.behaviour.params[k]);
    }
    if (state.transitions.empty()) continue;
    fmt::format_to(it, " --n{} {}", i, state.transitions.size());
    for (std::size_t j = 0; j < state.transitions.size(); ++j) {
      const fsm::Transition& t = state.transitions[j];
      const auto& c = module_info(fsm::conditions(), t.condition, "condition");
      fmt::format_to(it, " --n{}x{} {} --c{}x{} {}", i, j,
                     fsm::target_to_index(static_cast<int>(i), t.target), i, j, t.condition.id);
      for (std::size_t k = 0; k < c.params.size(); ++k) {
        fmt::format_to(it, " --{}{}x{} {}", c.params[k].key, i, j, t.condition.params[k]);
      }
    }
  }
  return out;
}

std::vector<std::string> split(std::string_view text) {
  constexpr std::string_view kSpace = " \t\n\r\v\f";
  std::vector<std::string> tokens;
  std::size_t pos = text.find_first_not_of(kSpace);
  while (pos != std::string_view::npos) {
    std::size_t end = text.find_first_of(kSpace, pos);
    if (end == std::string_view::npos) end = text.size();
    tokens.emplace_back(text.substr(pos, end - pos));
    pos = text.find_first_not_of(kSpace, end);
  }
  return tokens;
}

}  // namespace automode::grammar

#include "grammar/codec.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "fsm/registry.hpp"
#include "sim/error.hpp"

namespace automode::grammar {
namespace {

using fsm::Module;
using fsm::Spec;
using fsm::State;
using fsm::Transition;

// Builders (plain functions: GCC 12 warns falsely on nested braced vectors).
Module mod(int id, std::vector<double> params = {}) {
  Module m;
  m.id = id;
  m.params = std::move(params);
  return m;
}
Transition to(int target, Module condition) {
  Transition t;
  t.target = target;
  t.condition = std::move(condition);
  return t;
}
State state(Module behaviour, std::vector<Transition> transitions = {}) {
  State s;
  s.behaviour = std::move(behaviour);
  s.transitions = std::move(transitions);
  return s;
}
Spec spec_of(std::vector<State> states) {
  Spec spec;
  spec.states = std::move(states);
  return spec;
}

// The message parse() throws for `text`, or "" if it parses.
std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// --- Malformed strings: each violation of docs/grammar.md (Validation), exact message. ---

struct Malformed {
  const char* text;
  const char* message;
};

// Valid prefixes the cases below build on.
#define TWO_STOPS "--nstates 2 --s0 1 --s1 1"
#define ONE_TRANSITION TWO_STOPS " --n0 1 --n0x0 0"

const Malformed kMalformed[] = {
    // Missing, duplicate, valueless and unknown keys.
    {"", "missing --nstates"},
    {"--s0 1", "missing --nstates"},
    {"--fsm-config", "missing --nstates"},
    {"--nstates", "--nstates: missing value"},
    {"--nstates 1 --s0", "--s0: missing value"},
    {"--nstates 1 --s0 --rwm0 5", "--s0: missing value"},
    {"--nstates 1 --nstates 1 --s0 1", "--nstates given twice"},
    {TWO_STOPS " --s1 2", "--s1 given twice"},
    {"--nstates 1 --s0 1 --foo 3", "--foo: unknown token"},
    {"--nstates 1 --s0 1 7", "7: unknown token"},
    {"nstates 1 --s0 1", "nstates: unknown token"},
    {"--nstates 1 --s0 1 --fsm-config 1", "--fsm-config: unknown token"},
    {"--nstates 1 --s00 1", "--s00: unknown token"},
    {"--nstates 1 --s-1 1", "--s-1: unknown token"},
    {"--nstates 1 --s0x0 1", "--s0x0: unknown token"},
    {"--nstates 1 --s0 1 --n0x 1", "--n0x: unknown token"},
    {"--nstates 1 --s0 0 --rwm0x0 5", "--rwm0x0: unknown token"},
    {"--nstates 1 --s0 1 --w0 5", "--w0: unknown token"},
    {"--nstates 1 --s0 1 --S0 1", "--S0: unknown token"},
    // Numbers: integers, ids, ranges.
    {"--nstates x", "--nstates: \"x\" is not an integer"},
    {"--nstates 2.0", "--nstates: \"2.0\" is not an integer"},
    {"--nstates 0", "--nstates: 0 out of range [1, 4]"},
    {"--nstates 5", "--nstates: 5 out of range [1, 4]"},
    {"--nstates 99999999999", "--nstates: 99999999999 out of range [1, 4]"},
    {"--nstates 1 --s0 6", "--s0: 6 out of range [0, 5]"},
    {"--nstates 1 --s0 -1", "--s0: -1 out of range [0, 5]"},
    {"--nstates 1 --s0 1.5", "--s0: \"1.5\" is not an integer"},
    {"--nstates 1 --s0 0 --rwm0 abc", "--rwm0: \"abc\" is not an integer"},
    {"--nstates 1 --s0 0 --rwm0 7.5", "--rwm0: \"7.5\" is not an integer"},
    {"--nstates 1 --s0 0 --rwm0 7.0", "--rwm0: \"7.0\" is not an integer"},
    {"--nstates 1 --s0 0 --rwm0 1e1", "--rwm0: \"1e1\" is not an integer"},
    {"--nstates 1 --s0 0 --rwm0 +5", "--rwm0: \"+5\" is not an integer"},
    {"--nstates 1 --s0 0 --rwm0 0", "--rwm0: 0 out of range [1, 100]"},
    {"--nstates 1 --s0 0 --rwm0 101", "--rwm0: 101 out of range [1, 100]"},
    {"--nstates 1 --s0 0 --rwm0 -99999999999", "--rwm0: -99999999999 out of range [1, 100]"},
    {"--nstates 1 --s0 4 --att0 5.5", "--att0: 5.5 out of range [1, 5]"},
    {"--nstates 1 --s0 4 --att0 0.999", "--att0: 0.999 out of range [1, 5]"},
    {"--nstates 1 --s0 4 --att0 nan", "--att0: \"nan\" is not a number"},
    {"--nstates 1 --s0 4 --att0 inf", "--att0: \"inf\" is not a number"},
    {"--nstates 1 --s0 4 --att0 -inf", "--att0: \"-inf\" is not a number"},
    {"--nstates 1 --s0 5 --rep0 3x", "--rep0: \"3x\" is not a number"},
    {"--nstates 1 --s0 5 --rep0 0x2", "--rep0: \"0x2\" is not a number"},
    {"--nstates 1 --s0 5 --rep0 3,5", "--rep0: \"3,5\" is not a number"},
    {"--nstates 1 --s0 5 --rep0 abc", "--rep0: \"abc\" is not a number"},
    {"--nstates 1 --s0 5 --rep0 +2", "--rep0: \"+2\" is not a number"},
    {"--nstates 1 --s0 0 --rwm0 inf", "--rwm0: \"inf\" is not an integer"},
    {"--nstates 1 --s0 5 --rep0 1e999", "--rep0: 1e999 out of range [1, 5]"},
    // Missing states and behaviour parameters.
    {"--nstates 1", "missing --s0"},
    {"--nstates 2 --s0 1", "missing --s1"},
    {"--nstates 1 --s0 0", "missing --rwm0 (state 0 is exploration)"},
    {"--nstates 1 --s0 4", "missing --att0 (state 0 is attraction)"},
    {"--nstates 2 --s0 1 --s1 5", "missing --rep1 (state 1 is repulsion)"},
    // A parameter given to a module that takes none or another one.
    {"--nstates 1 --s0 0 --rwm0 5 --att0 2",
     "--att0: parameter of attraction, but state 0 is exploration"},
    {"--nstates 1 --s0 1 --rwm0 5", "--rwm0: parameter of exploration, but state 0 is stop"},
    {"--nstates 1 --s0 4 --att0 2 --rep0 2",
     "--rep0: parameter of repulsion, but state 0 is attraction"},
    {"--nstates 1 --s0 2 --att0 2", "--att0: parameter of attraction, but state 0 is phototaxis"},
    {ONE_TRANSITION " --c0x0 0 --p0x0 1 --w0x0 3",
     "--w0x0: parameter of neighbour-count or inverted-neighbour-count, but transition 0x0 is "
     "black-floor"},
    {ONE_TRANSITION " --c0x0 5 --p0x0 1 --w0x0 3",
     "--w0x0: parameter of neighbour-count or inverted-neighbour-count, but transition 0x0 is "
     "fixed-probability"},
    // Transition counts, targets, conditions and their parameters.
    {TWO_STOPS " --n0 5", "--n0: 5 out of range [0, 4]"},
    {TWO_STOPS " --n0 -1", "--n0: -1 out of range [0, 4]"},
    {TWO_STOPS " --n0 x", "--n0: \"x\" is not an integer"},
    {"--nstates 1 --s0 1 --n0 1", "--n0: state 0 cannot have transitions (--nstates 1)"},
    {TWO_STOPS " --n0 1", "missing --n0x0"},
    {TWO_STOPS " --n0 2 --n0x0 0 --c0x0 5 --p0x0 1", "missing --n0x1"},
    {ONE_TRANSITION, "missing --c0x0"},
    {ONE_TRANSITION " --c0x0 0", "missing --p0x0 (transition 0x0 is black-floor)"},
    {ONE_TRANSITION " --c0x0 1", "missing --p0x0 (transition 0x0 is gray-floor)"},
    {ONE_TRANSITION " --c0x0 2", "missing --p0x0 (transition 0x0 is white-floor)"},
    {ONE_TRANSITION " --c0x0 3 --p0x0 2", "missing --w0x0 (transition 0x0 is neighbour-count)"},
    {ONE_TRANSITION " --c0x0 3 --w0x0 2", "missing --p0x0 (transition 0x0 is neighbour-count)"},
    {ONE_TRANSITION " --c0x0 4 --w0x0 2",
     "missing --p0x0 (transition 0x0 is inverted-neighbour-count)"},
    {ONE_TRANSITION " --c0x0 5", "missing --p0x0 (transition 0x0 is fixed-probability)"},
    {ONE_TRANSITION " --c0x0 6 --p0x0 1", "--c0x0: 6 out of range [0, 5]"},
    {ONE_TRANSITION " --c0x0 -1 --p0x0 1", "--c0x0: -1 out of range [0, 5]"},
    {ONE_TRANSITION " --c0x0 x --p0x0 1", "--c0x0: \"x\" is not an integer"},
    {TWO_STOPS " --n1 1 --n1x0 1 --c1x0 5 --p1x0 1", "--n1x0: 1 out of range [0, 0] (--nstates 2)"},
    {TWO_STOPS " --n1 1 --n1x0 2 --c1x0 5 --p1x0 1", "--n1x0: 2 out of range [0, 0] (--nstates 2)"},
    {"--nstates 4 --s0 1 --s1 1 --s2 1 --s3 1 --n0 1 --n0x0 -1 --c0x0 5 --p0x0 1",
     "--n0x0: -1 out of range [0, 2] (--nstates 4)"},
    {"--nstates 4 --s0 1 --s1 1 --s2 1 --s3 1 --n3 1 --n3x0 3 --c3x0 5 --p3x0 1",
     "--n3x0: 3 out of range [0, 2] (--nstates 4)"},
    {ONE_TRANSITION " --c0x0 0 --p0x0 1.5", "--p0x0: 1.5 out of range [0, 1]"},
    {ONE_TRANSITION " --c0x0 5 --p0x0 -0.1", "--p0x0: -0.1 out of range [0, 1]"},
    {ONE_TRANSITION " --c0x0 5 --p0x0 .", "--p0x0: \".\" is not a number"},
    {ONE_TRANSITION " --c0x0 3 --p0x0 2.5 --w0x0 1", "--p0x0: \"2.5\" is not an integer"},
    {ONE_TRANSITION " --c0x0 3 --p0x0 11 --w0x0 1", "--p0x0: 11 out of range [0, 10]"},
    {ONE_TRANSITION " --c0x0 4 --p0x0 1 --w0x0 20.5", "--w0x0: 20.5 out of range [0, 20]"},
    {ONE_TRANSITION " --c0x0 4 --p0x0 1 --w0x0 -1e-9", "--w0x0: -1e-9 out of range [0, 20]"},
    // Keys of states and transitions that do not exist.
    {TWO_STOPS " --s2 1", "--s2: state 2 does not exist (--nstates 2)"},
    {"--nstates 1 --s0 1 --rwm3 5", "--rwm3: state 3 does not exist (--nstates 1)"},
    {TWO_STOPS " --n2 1", "--n2: state 2 does not exist (--nstates 2)"},
    {TWO_STOPS " --c5x0 1", "--c5x0: state 5 does not exist (--nstates 2)"},
    {ONE_TRANSITION " --c0x0 5 --p0x0 1 --n0x3 0", "--n0x3: transition 3 does not exist (--n0 1)"},
    {TWO_STOPS " --c1x0 5", "--c1x0: transition 0 does not exist (no --n1)"},
    {TWO_STOPS " --n1 0 --p1x0 0.5", "--p1x0: transition 0 does not exist (--n1 0)"},
    {"--nstates 1 --s0 1 --n0x0 0", "--n0x0: transition 0 does not exist (no --n0)"},
};

TEST(Codec, RejectsMalformedStringsWithExactMessages) {
  static_assert(std::size(kMalformed) >= 40);
  for (const Malformed& m : kMalformed) {
    EXPECT_EQ(error_of(m.text), m.message) << "input: " << m.text;
  }
}

TEST(Codec, ErrorsAreOneLine) {
  for (const Malformed& m : kMalformed) {
    EXPECT_EQ(error_of(m.text).find('\n'), std::string::npos) << m.text;
  }
}

TEST(Codec, EmptyValueTokenIsNotANumber) {
  const std::vector<std::string> tokens = {"--nstates", "1", "--s0", "4", "--att0", ""};
  try {
    parse(std::span<const std::string>(tokens));
    FAIL() << "parsed";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--att0: \"\" is not a number");
  }
}

// --- Accepted forms. ---

TEST(Codec, SkipsLeadingFsmConfig) {
  const Spec expected = spec_of({state(mod(1))});
  EXPECT_EQ(parse("--fsm-config --nstates 1 --s0 1"), expected);
  const std::vector<std::string> tokens = {"--fsm-config", "--nstates", "1", "--s0", "1"};
  EXPECT_EQ(parse(std::span<const std::string>(tokens)), expected);
}

TEST(Codec, RealsAcceptDecimalAndExponentForms) {
  // ".25e1" and "2." are not numbers of our grammar (docs/numbers.md).
  for (const char* text : {"2.5", "2.50", "25e-1", "0.25E1", "2.5e+0", "5", "1"}) {
    const Spec spec = parse(std::string("--nstates 1 --s0 4 --att0 ") + text);
    EXPECT_EQ(spec.states[0].behaviour.params[0], std::stod(text)) << text;
  }
}

TEST(Codec, NegativeZeroReadsAsZero) {
  const Spec spec = parse(ONE_TRANSITION " --c0x0 5 --p0x0 -0");
  EXPECT_FALSE(std::signbit(spec.states[0].transitions[0].condition.params[0]));
  EXPECT_EQ(format(spec), "--nstates 2 --s0 1 --n0 1 --n0x0 0 --c0x0 5 --p0x0 0 --s1 1");
}

TEST(Codec, TransitionCountAbsentOrZeroMeansNone) {
  const Spec expected = spec_of({state(mod(1)), state(mod(1))});
  EXPECT_EQ(parse(TWO_STOPS), expected);
  EXPECT_EQ(parse(TWO_STOPS " --n0 0 --n1 0"), expected);
  EXPECT_EQ(parse("--nstates 1 --s0 1 --n0 0"), spec_of({state(mod(1))}));
  EXPECT_EQ(format(expected), TWO_STOPS);
}

TEST(Codec, TargetIsAnIndexIntoTheOtherStates) {
  // From state 1 of 4 the other states are [0, 2, 3].
  const Spec spec = parse(
      "--nstates 4 --s0 1 --s2 1 --s3 1 --s1 1 --n1 3 --n1x0 0 --c1x0 5 --p1x0 1 --n1x1 1 "
      "--c1x1 5 --p1x1 1 --n1x2 2 --c1x2 5 --p1x2 1");
  ASSERT_EQ(spec.states[1].transitions.size(), 3u);
  EXPECT_EQ(spec.states[1].transitions[0].target, 0);
  EXPECT_EQ(spec.states[1].transitions[1].target, 2);
  EXPECT_EQ(spec.states[1].transitions[2].target, 3);
}

TEST(Codec, SplitsOnAnyWhitespace) {
  EXPECT_EQ(split(" \t--nstates\n1\r\n --s0  1 \f\v"),
            (std::vector<std::string>{"--nstates", "1", "--s0", "1"}));
  EXPECT_TRUE(split("").empty());
  EXPECT_TRUE(split(" \n\t ").empty());
  EXPECT_EQ(split("x"), std::vector<std::string>{"x"});
}

TEST(Codec, FormatsCanonically) {
  Spec spec;
  spec.states.push_back(state(mod(4, {3.5}), {to(1, mod(3, {2, 7.25}))}));
  spec.states.push_back(state(mod(0, {50}), {to(0, mod(5, {0.05})), to(0, mod(2, {1e-7}))}));
  EXPECT_EQ(format(spec),
            "--nstates 2 --s0 4 --att0 3.5 --n0 1 --n0x0 0 --c0x0 3 --p0x0 2 --w0x0 7.25 "
            "--s1 0 --rwm1 50 --n1 2 --n1x0 0 --c1x0 5 --p1x0 0.05 --n1x1 0 --c1x1 2 "
            "--p1x1 1e-07");
  EXPECT_EQ(parse(format(spec)), spec);
}

TEST(Codec, FormatRejectsSpecsOutsideTheRegistry) {
  EXPECT_THROW(format(spec_of({state(mod(6))})), Error);
  EXPECT_THROW(format(spec_of({state(mod(0))})), Error);  // exploration without tau
}

// --- The reference PFSMs (tests/data/peer-runs.tsv, docs/fidelity.md). ---

struct Reference {
  const char* name;
  const char* text;
  Spec spec;
};

std::vector<Reference> references() {
  return {
      {"PA1",
       "--nstates 2 --s0 4 --att0 3 --n0 1 --n0x0 0 --c0x0 0 --p0x0 1 --s1 1 --n1 1 --n1x0 0 "
       "--c1x0 5 --p1x0 0.25",
       spec_of(
           {state(mod(4, {3}), {to(1, mod(0, {1}))}), state(mod(1, {}), {to(0, mod(5, {0.25}))})})},
      {"PA2", "--nstates 1 --s0 0 --rwm0 50", spec_of({state(mod(0, {50}))})},
      {"PA3",
       "--nstates 2 --s0 0 --rwm0 10 --n0 1 --n0x0 0 --c0x0 0 --p0x0 0.9 --s1 1 --n1 1 "
       "--n1x0 0 --c1x0 4 --p1x0 2 --w1x0 5",
       spec_of({state(mod(0, {10}), {to(1, mod(0, {0.9}))}),
                state(mod(1, {}), {to(0, mod(4, {2, 5}))})})},
      {"PA4",
       "--nstates 2 --s0 5 --rep0 1 --n0 1 --n0x0 0 --c0x0 0 --p0x0 1 --s1 1 --n1 1 --n1x0 0 "
       "--c1x0 1 --p1x0 0.1",
       spec_of(
           {state(mod(5, {1}), {to(1, mod(0, {1}))}), state(mod(1, {}), {to(0, mod(1, {0.1}))})})},
      {"PF1",
       "--nstates 2 --s0 0 --rwm0 50 --n0 1 --n0x0 0 --c0x0 0 --p0x0 1 --s1 2 --n1 1 --n1x0 0 "
       "--c1x0 2 --p1x0 1",
       spec_of(
           {state(mod(0, {50}), {to(1, mod(0, {1}))}), state(mod(2, {}), {to(0, mod(2, {1}))})})},
      {"PF2", "--nstates 1 --s0 0 --rwm0 50", spec_of({state(mod(0, {50}))})},
      {"PF3",
       "--nstates 2 --s0 3 --n0 1 --n0x0 0 --c0x0 5 --p0x0 0.05 --s1 0 --rwm1 20 --n1 1 "
       "--n1x0 0 --c1x0 2 --p1x0 0.5",
       spec_of({state(mod(3, {}), {to(1, mod(5, {0.05}))}),
                state(mod(0, {20}), {to(0, mod(2, {0.5}))})})},
  };
}

TEST(Codec, ParsesTheReferencePfsms) {
  for (const Reference& r : references()) {
    EXPECT_EQ(parse(r.text), r.spec) << r.name;
    EXPECT_EQ(parse(std::string("--fsm-config ") + r.text), r.spec) << r.name;
    // Their strings are already canonical.
    EXPECT_EQ(format(r.spec), r.text) << r.name;
  }
}

// --- Random valid specs. ---

// Deterministic draws: mt19937_64's sequence is fixed by the standard, and the mappings
// below are ours, so the specs are the same with every standard library.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : engine_(seed) {}
  int integer(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(engine_() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  std::uint64_t bits() { return engine_(); }

  double param(const fsm::ParamInfo& p) {
    if (p.type == fsm::ParamType::kInteger) {
      return integer(static_cast<int>(p.lo), static_cast<int>(p.hi));
    }
    switch (integer(0, 5)) {
      case 0:
        return p.lo;
      case 1:
        return p.hi;
      case 2:  // irace's 4 digits
        return std::round((p.lo + unit() * (p.hi - p.lo)) * 1e4) / 1e4;
      case 3:  // tiny, printed in exponent form
        return p.lo + unit() * 1e-6;
      default:  // any double of the range
        return p.lo + unit() * (p.hi - p.lo);
    }
  }

 private:
  std::mt19937_64 engine_;
};

template <typename Info>
Module random_module(Draw& draw, const std::vector<Info>& table) {
  const Info& info =
      table[static_cast<std::size_t>(draw.integer(0, static_cast<int>(table.size()) - 1))];
  Module m = mod(info.id);
  for (const fsm::ParamInfo& p : info.params) m.params.push_back(draw.param(p));
  return m;
}

Spec random_spec(Draw& draw) {
  Spec spec;
  const int n = draw.integer(1, 4);
  for (int i = 0; i < n; ++i) {
    State s = state(random_module(draw, fsm::behaviours()));
    const int k = n == 1 ? 0 : draw.integer(0, 4);
    for (int j = 0; j < k; ++j) {
      const int target = fsm::index_to_target(i, draw.integer(0, n - 2));
      s.transitions.push_back(to(target, random_module(draw, fsm::conditions())));
    }
    spec.states.push_back(s);
  }
  return spec;
}

TEST(Codec, RoundTripsRandomSpecs) {
  Draw draw(20140101);
  std::array<int, 6> behaviours{}, conditions{};
  std::array<int, 5> states{}, transitions{};
  for (int trial = 0; trial < 10000; ++trial) {
    const Spec spec = random_spec(draw);
    const std::string text = format(spec);
    ASSERT_EQ(parse(text), spec) << text;
    ASSERT_EQ(format(parse(text)), text);
    ++states[spec.states.size()];
    for (const State& s : spec.states) {
      ++behaviours[static_cast<std::size_t>(s.behaviour.id)];
      ++transitions[s.transitions.size()];
      for (const Transition& t : s.transitions) {
        ++conditions[static_cast<std::size_t>(t.condition.id)];
      }
    }
  }
  for (int count : behaviours) EXPECT_GT(count, 0);
  for (int count : conditions) EXPECT_GT(count, 0);
  for (std::size_t n = 1; n <= 4; ++n) EXPECT_GT(states[n], 0) << n;
  for (int count : transitions) EXPECT_GT(count, 0);
}

TEST(Codec, TokenOrderDoesNotMatter) {
  Draw draw(7);
  for (int trial = 0; trial < 2000; ++trial) {
    const Spec spec = random_spec(draw);
    const std::vector<std::string> tokens = split(format(spec));
    std::vector<std::pair<std::string, std::string>> pairs;
    for (std::size_t i = 0; i + 1 < tokens.size(); i += 2)
      pairs.emplace_back(tokens[i], tokens[i + 1]);
    // Fisher-Yates with our own draws.
    for (std::size_t i = pairs.size(); i > 1; --i) {
      std::swap(pairs[i - 1], pairs[draw.bits() % i]);
    }
    std::string text = trial % 2 ? "--fsm-config" : "";
    for (const auto& [key, value] : pairs) text += "\n" + key + "\t" + value;
    ASSERT_EQ(parse(text), spec) << text;
  }
}

// --- What the real irace 3.5 samples from grammar/vanilla.txt. ---

TEST(Codec, ParsesEveryConfigurationIraceSamples) {
  std::ifstream file(AUTOMODE_SOURCE_DIR "/tests/data/irace-sampled-configurations.txt");
  ASSERT_TRUE(file) << "missing tests/data/irace-sampled-configurations.txt";
  std::array<int, 6> behaviours{}, conditions{};
  std::array<int, 5> states{};
  int lines = 0;
  for (std::string line; std::getline(file, line);) {
    if (line.empty() || line[0] == '#') continue;
    ++lines;
    Spec spec;
    ASSERT_NO_THROW(spec = parse(line)) << line << "\n" << error_of(line);
    // irace builds command lines in file order, which is our canonical order.
    EXPECT_EQ(format(spec), line);
    ++states[spec.states.size()];
    for (const State& s : spec.states) {
      ++behaviours[static_cast<std::size_t>(s.behaviour.id)];
      for (const Transition& t : s.transitions) {
        ++conditions[static_cast<std::size_t>(t.condition.id)];
      }
    }
  }
  EXPECT_GE(lines, 1000);
  for (int count : behaviours) EXPECT_GT(count, 0);
  for (int count : conditions) EXPECT_GT(count, 0);
  for (std::size_t n = 1; n <= 4; ++n) EXPECT_GT(states[n], 0) << n;
}

}  // namespace
}  // namespace automode::grammar

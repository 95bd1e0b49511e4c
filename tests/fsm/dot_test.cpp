// fsm::to_dot (Fig. 6 style): states with their behaviour and parameters, edges with their
// condition and parameters, the initial state double-circled.
#include "fsm/dot.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "fsm/registry.hpp"
#include "fsm/spec.hpp"
#include "tests/support/text.hpp"

namespace automode::fsm {
namespace {

using testing::lines_of;

// S0 exploration tau 37 -> S1 (black floor 0.25), S0 -> S2 (fixed 0.75);
// S1 attraction alpha 2.5 -> S2 (neighbour count xi 3, eta 4.5); S2 stop -> S0 (inverted
// neighbour count xi 0, eta 12.25).
Spec example() {
  // Built step by step (nested braced lists trip GCC 12's -Wrestrict false positive at -O3).
  Spec spec;
  spec.states.resize(3);
  spec.states[0].behaviour = Module{0, {37}};
  spec.states[0].transitions.push_back(Transition{1, Module{0, {0.25}}});
  spec.states[0].transitions.push_back(Transition{2, Module{5, {0.75}}});
  spec.states[1].behaviour = Module{4, {2.5}};
  spec.states[1].transitions.push_back(Transition{2, Module{3, {3, 4.5}}});
  spec.states[2].behaviour = Module{1, {}};
  spec.states[2].transitions.push_back(Transition{0, Module{4, {0, 12.25}}});
  return spec;
}

// The one line that contains `key`; fails if there is not exactly one.
std::string line_with(const std::string& dot, const std::string& key) {
  std::string found;
  int n = 0;
  for (const std::string& l : lines_of(dot)) {
    if (l.find(key) != std::string::npos) {
      found = l;
      ++n;
    }
  }
  EXPECT_EQ(n, 1) << "lines containing '" << key << "' in\n" << dot;
  return found;
}

// The node statement of state i: the line that starts (after indentation) with "s<i> [".
std::string node_line(const std::string& dot, int i) {
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "s" + to_string(i) + " [".
  std::string head = "s";
  head += std::to_string(i);
  head += " [";
  std::string found;
  int n = 0;
  for (const std::string& l : lines_of(dot)) {
    const auto first = l.find_first_not_of(' ');
    if (first != std::string::npos && l.compare(first, head.size(), head) == 0) {
      found = l;
      ++n;
    }
  }
  EXPECT_EQ(n, 1) << "node lines of state " << i << " in\n" << dot;
  return found;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(Dot, IsADigraph) {
  const std::string dot = to_dot(example());
  EXPECT_EQ(dot.rfind("digraph", 0), 0u);
  EXPECT_TRUE(contains(dot, "}"));
}

TEST(Dot, StatesCarryTheirBehaviourAndParameters) {
  const std::string dot = to_dot(example());
  const std::string s0 = node_line(dot, 0);
  EXPECT_TRUE(contains(s0, "Exploration")) << s0;
  EXPECT_TRUE(contains(s0, "tau = 37")) << s0;
  const std::string s1 = node_line(dot, 1);
  EXPECT_TRUE(contains(s1, "Attraction")) << s1;
  EXPECT_TRUE(contains(s1, "alpha = 2.5")) << s1;
  const std::string s2 = node_line(dot, 2);
  EXPECT_TRUE(contains(s2, "Stop")) << s2;
  EXPECT_FALSE(contains(s2, " = ")) << s2;  // stop has no parameter
}

TEST(Dot, OnlyTheInitialStateIsDoubleCircled) {
  const std::string dot = to_dot(example());
  EXPECT_TRUE(contains(node_line(dot, 0), "doublecircle"));
  EXPECT_FALSE(contains(node_line(dot, 1), "doublecircle"));
  EXPECT_FALSE(contains(node_line(dot, 2), "doublecircle"));
  EXPECT_EQ(dot.find("doublecircle"), dot.rfind("doublecircle"));
}

TEST(Dot, EdgesCarryTheirConditionAndParameters) {
  const std::string dot = to_dot(example());
  const std::string e01 = line_with(dot, "s0 -> s1");
  EXPECT_TRUE(contains(e01, "Black floor")) << e01;
  EXPECT_TRUE(contains(e01, "beta = 0.25")) << e01;
  const std::string e02 = line_with(dot, "s0 -> s2");
  EXPECT_TRUE(contains(e02, "Fixed probability")) << e02;
  EXPECT_TRUE(contains(e02, "beta = 0.75")) << e02;
  const std::string e12 = line_with(dot, "s1 -> s2");
  EXPECT_TRUE(contains(e12, "Neighbour count")) << e12;
  EXPECT_FALSE(contains(e12, "Inverted")) << e12;
  EXPECT_TRUE(contains(e12, "xi = 3")) << e12;
  EXPECT_TRUE(contains(e12, "eta = 4.5")) << e12;
  const std::string e20 = line_with(dot, "s2 -> s0");
  EXPECT_TRUE(contains(e20, "Inverted neighbour count")) << e20;
  EXPECT_TRUE(contains(e20, "xi = 0")) << e20;
  EXPECT_TRUE(contains(e20, "eta = 12.25")) << e20;
  EXPECT_FALSE(contains(dot, "s1 -> s0"));
  EXPECT_FALSE(contains(dot, "s2 -> s1"));
}

TEST(Dot, StatesAreDrawnInTheirBehavioursColour) {
  const std::string dot = to_dot(example());
  // docs/trace.md, "Colours": exploration blue, attraction green, stop vermillion; the fill
  // is the same colour at a quarter opacity.
  EXPECT_TRUE(contains(node_line(dot, 0), "color=\"#0072b2\", fillcolor=\"#0072b240\""));
  EXPECT_TRUE(contains(node_line(dot, 1), "color=\"#009e73\""));
  EXPECT_TRUE(contains(node_line(dot, 2), "color=\"#d55e00\""));
}

TEST(Dot, ColoursAreDistinctAndOfTheFormRrggbb) {
  std::set<std::string_view> seen;
  for (const BehaviourInfo& b : behaviours()) {
    ASSERT_EQ(b.colour.size(), 7u) << b.name;
    EXPECT_EQ(b.colour[0], '#') << b.name;
    EXPECT_EQ(b.colour.find_first_not_of("0123456789abcdef", 1), std::string_view::npos) << b.name;
    EXPECT_TRUE(seen.insert(b.colour).second) << b.name;
  }
  EXPECT_FALSE(seen.count(kNoBehaviourColour));
}

TEST(Dot, SingleStateHasNoEdges) {
  Spec single;
  single.states.resize(1);
  single.states[0].behaviour = Module{2, {}};
  const std::string dot = to_dot(single);
  EXPECT_TRUE(contains(node_line(dot, 0), "Phototaxis"));
  EXPECT_TRUE(contains(node_line(dot, 0), "doublecircle"));
  EXPECT_FALSE(contains(dot, "->"));
}

}  // namespace
}  // namespace automode::fsm

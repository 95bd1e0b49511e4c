#include "fsm/registry.hpp"

#include "fsm/behaviours.hpp"
#include "fsm/conditions.hpp"

namespace automode::fsm {

namespace {
constexpr ParamType kInt = ParamType::kInteger;
constexpr ParamType kReal = ParamType::kReal;
}  // namespace

const std::vector<BehaviourInfo>& behaviours() {
  static const std::vector<BehaviourInfo> table = {
      {0,
       "exploration",
       "Exploration",
       "#0072b2",
       {{"rwm", "RWM", "tau", kInt, 1, 100}},
       make_exploration},
      {1, "stop", "Stop", "#d55e00", {}, make_stop},
      {2, "phototaxis", "Phototaxis", "#e69f00", {}, make_phototaxis},
      {3, "anti-phototaxis", "Anti-phototaxis", "#56b4e9", {}, make_anti_phototaxis},
      {4,
       "attraction",
       "Attraction",
       "#009e73",
       {{"att", "ATT", "alpha", kReal, 1, 5}},
       make_attraction},
      {5,
       "repulsion",
       "Repulsion",
       "#cc79a7",
       {{"rep", "REP", "alpha", kReal, 1, 5}},
       make_repulsion},
  };
  return table;
}

const std::vector<ConditionInfo>& conditions() {
  static const std::vector<ConditionInfo> table = {
      {0, "black-floor", "Black floor", {{"p", "P", "beta", kReal, 0, 1}}, make_black_floor},
      {1, "gray-floor", "Gray floor", {{"p", "P", "beta", kReal, 0, 1}}, make_gray_floor},
      {2, "white-floor", "White floor", {{"p", "P", "beta", kReal, 0, 1}}, make_white_floor},
      {3,
       "neighbour-count",
       "Neighbour count",
       {{"p", "B", "xi", kInt, 0, 10}, {"w", "W", "eta", kReal, 0, 20}},
       make_neighbour_count},
      {4,
       "inverted-neighbour-count",
       "Inverted neighbour count",
       {{"p", "BI", "xi", kInt, 0, 10}, {"w", "WI", "eta", kReal, 0, 20}},
       make_inverted_neighbour_count},
      {5,
       "fixed-probability",
       "Fixed probability",
       {{"p", "P", "beta", kReal, 0, 1}},
       make_fixed_probability},
  };
  return table;
}

}  // namespace automode::fsm

// The module registry (docs/modules.md): ids 0..5 in order, names, switch keys, types and ranges.
#include "fsm/registry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string_view>
#include <vector>

#include "tests/fsm/fsm_fixtures.hpp"

namespace automode::fsm {
namespace {

using namespace automode::fsm::testing;

struct Expected {
  std::string_view key;
  ParamType type;
  double lo, hi;
};

void expect_params(const std::vector<ParamInfo>& got, const std::vector<Expected>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    SCOPED_TRACE(::testing::Message() << "parameter " << k);
    EXPECT_EQ(got[k].key, want[k].key);
    EXPECT_EQ(got[k].type, want[k].type);
    EXPECT_EQ(got[k].lo, want[k].lo);
    EXPECT_EQ(got[k].hi, want[k].hi);
    EXPECT_FALSE(got[k].irace_name.empty());
    EXPECT_FALSE(got[k].symbol.empty());
  }
}

constexpr ParamType kInt = ParamType::kInteger;
constexpr ParamType kReal = ParamType::kReal;

TEST(Registry, BehaviourIdsNamesAndParameters) {
  const auto& b = behaviours();
  ASSERT_EQ(b.size(), 6u);
  const std::vector<std::string_view> names = {"exploration",     "stop",       "phototaxis",
                                               "anti-phototaxis", "attraction", "repulsion"};
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(b[i].id, static_cast<int>(i));
    EXPECT_EQ(b[i].name, names[i]);
    EXPECT_FALSE(b[i].label.empty());
    EXPECT_NE(b[i].make, nullptr);
  }
  expect_params(b[0].params, {{"rwm", kInt, 1, 100}});
  expect_params(b[1].params, {});
  expect_params(b[2].params, {});
  expect_params(b[3].params, {});
  expect_params(b[4].params, {{"att", kReal, 1, 5}});
  expect_params(b[5].params, {{"rep", kReal, 1, 5}});
  EXPECT_EQ(b[0].params[0].symbol, "tau");
  EXPECT_EQ(b[4].params[0].symbol, "alpha");
  EXPECT_EQ(b[5].params[0].symbol, "alpha");
}

TEST(Registry, ConditionIdsNamesAndParameters) {
  const auto& c = conditions();
  ASSERT_EQ(c.size(), 6u);
  const std::vector<std::string_view> names = {"black-floor",
                                               "gray-floor",
                                               "white-floor",
                                               "neighbour-count",
                                               "inverted-neighbour-count",
                                               "fixed-probability"};
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c[i].id, static_cast<int>(i));
    EXPECT_EQ(c[i].name, names[i]);
    EXPECT_FALSE(c[i].label.empty());
    EXPECT_NE(c[i].make, nullptr);
  }
  for (int id : {0, 1, 2, 5}) {
    SCOPED_TRACE(::testing::Message() << "condition " << id);
    expect_params(c[static_cast<std::size_t>(id)].params, {{"p", kReal, 0, 1}});
    EXPECT_EQ(c[static_cast<std::size_t>(id)].params[0].symbol, "beta");
  }
  for (int id : {3, 4}) {
    SCOPED_TRACE(::testing::Message() << "condition " << id);
    // Registry order: xi (--pIxJ, integer 0..10), then eta (--wIxJ, real 0..20).
    expect_params(c[static_cast<std::size_t>(id)].params,
                  {{"p", kInt, 0, 10}, {"w", kReal, 0, 20}});
    EXPECT_EQ(c[static_cast<std::size_t>(id)].params[0].symbol, "xi");
    EXPECT_EQ(c[static_cast<std::size_t>(id)].params[1].symbol, "eta");
  }
  // The two neighbour conditions need distinct irace names (B/W and BI/WI, docs/grammar.md).
  EXPECT_NE(c[3].params[0].irace_name, c[4].params[0].irace_name);
  EXPECT_NE(c[3].params[1].irace_name, c[4].params[1].irace_name);
}

TEST(Registry, EveryModuleIsMadeAtItsRangeBounds) {
  sim::Rng rng(1, 1);
  const sim::RobotData data = fed(blank(), 5);
  for (const auto& info : behaviours()) {
    for (bool high : {false, true}) {
      std::vector<double> params;
      for (const auto& p : info.params) params.push_back(high ? p.hi : p.lo);
      auto b = info.make(params, model());
      ASSERT_NE(b, nullptr) << info.name;
      b->reset();
      const sim::Wheels w = b->step(data, rng);
      EXPECT_LE(std::abs(w.left), vbar()) << info.name;
      EXPECT_LE(std::abs(w.right), vbar()) << info.name;
    }
  }
  for (const auto& info : conditions()) {
    for (bool high : {false, true}) {
      std::vector<double> params;
      for (const auto& p : info.params) params.push_back(high ? p.hi : p.lo);
      auto c = info.make(params, model());
      ASSERT_NE(c, nullptr) << info.name;
      c->test(data, rng);
    }
  }
}

}  // namespace
}  // namespace automode::fsm

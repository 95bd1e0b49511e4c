// Sensing on demand (docs/model.md, "Sensing on demand"): Machine::needs() names the
// sensors of the current state's behaviour and conditions plus every sensor some state
// reads through a window (the ground vote, the message buffer), and a run that computes
// only those is bit-identical to one that computes every sensor every step, for the
// reference PFSMs and for 200 random valid PFSMs; the device counters show the laziness.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "fsm/machine.hpp"
#include "fsm/registry.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/rng.hpp"
#include "sim/world.hpp"
#include "tests/support/random_pfsm.hpp"

namespace automode::fsm {
namespace {

constexpr int kExploration = 0, kStop = 1, kPhototaxis = 2, kAttraction = 4;
constexpr int kBlackFloor = 0, kNeighbourCount = 3, kFixed = 5;

sim::Mission mission(const std::string& name) {
  return sim::load_mission(std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/missions/" + name +
                           ".toml");
}

sim::RunResult run(const Spec& spec, const sim::Mission& m, std::uint32_t seed,
                   sim::Sensing sensing) {
  sim::RunOptions options;
  options.trace = true;
  options.sensing = sensing;
  static const sim::Model model = sim::reference_model();
  return sim::run(m, model, machine_factory(spec), seed, options);
}

// Every pose of every step equal, bit for bit.
void expect_same_runs(const Spec& spec, const sim::Mission& m, std::uint32_t seed,
                      const std::string& what) {
  const sim::RunResult eager = run(spec, m, seed, sim::Sensing::kEager);
  const sim::RunResult lazy = run(spec, m, seed, sim::Sensing::kOnDemand);
  ASSERT_EQ(eager.trace.size(), lazy.trace.size()) << what;
  for (std::size_t t = 0; t < eager.trace.size(); ++t) {
    for (std::size_t i = 0; i < eager.trace[t].size(); ++i) {
      const sim::Pose& a = eager.trace[t][i];
      const sim::Pose& b = lazy.trace[t][i];
      ASSERT_TRUE(a.x == b.x && a.y == b.y && a.theta == b.theta)
          << what << ": robot " << i << " parts at step " << t;
    }
  }
  EXPECT_EQ(eager.score, lazy.score) << what;
}

Module module(int id, std::vector<double> params = {}) { return {id, std::move(params)}; }

// The PFSMs of tests/data/peer-runs.tsv (PA1..PF3), built by hand.
struct Named {
  std::string name, mission;
  Spec spec;
};
std::vector<Named> peer_pfsms() {
  auto st = [](Module b, std::vector<Transition> t = {}) {
    return State{std::move(b), std::move(t)};
  };
  return {
      {"PA1",
       "aggregation",
       {{st(module(kAttraction, {3}), {{1, module(kBlackFloor, {1})}}),
         st(module(kStop), {{0, module(kFixed, {0.25})}})}}},
      {"PA2", "aggregation", {{st(module(kExploration, {50}))}}},
      {"PA3",
       "aggregation",
       {{st(module(kExploration, {10}), {{1, module(kBlackFloor, {0.9})}}),
         st(module(kStop), {{0, module(4, {2, 5})}})}}},
      {"PA4",
       "aggregation",
       {{st(module(5, {1}), {{1, module(kBlackFloor, {1})}}),
         st(module(kStop), {{0, module(1, {0.1})}})}}},
      {"PF1",
       "foraging",
       {{st(module(kExploration, {50}), {{1, module(kBlackFloor, {1})}}),
         st(module(kPhototaxis), {{0, module(2, {1})}})}}},
      {"PF2", "foraging", {{st(module(kExploration, {50}))}}},
      {"PF3",
       "foraging",
       {{st(module(3), {{1, module(kFixed, {0.05})}}),
         st(module(kExploration, {20}), {{0, module(2, {0.5})}})}}},
  };
}

TEST(MachineNeeds, EagerAndOnDemandRunsAreIdenticalForThePeerPfsms) {
  for (const Named& p : peer_pfsms()) {
    const sim::Mission m = mission(p.mission);
    for (std::uint32_t seed : {1u, 2u}) expect_same_runs(p.spec, m, seed, p.name);
  }
}

using testing::random_spec;

TEST(MachineNeeds, EagerAndOnDemandRunsAreIdenticalFor200RandomPfsms) {
  sim::Rng rng(2026, 17);
  sim::Mission agg = mission("aggregation"), forage = mission("foraging");
  agg.duration = forage.duration = 40.0;  // 400 steps: enough to visit the states
  for (int k = 0; k < 200; ++k) {
    const Spec spec = random_spec(rng);
    expect_same_runs(spec, k % 2 ? forage : agg, static_cast<std::uint32_t>(100 + k),
                     "random PFSM " + std::to_string(k));
    if (HasFatalFailure()) return;
  }
}

TEST(MachineNeeds, NeedsFollowTheCurrentStateAndTheWindows) {
  const sim::Model& model = sim::reference_model();
  auto st = [](Module b, std::vector<Transition> t = {}) {
    return State{std::move(b), std::move(t)};
  };
  // Exploration alone reads proximity only.
  EXPECT_EQ(Machine({{st(module(kExploration, {5}))}}, model).needs(), sim::kSenseProximity);
  // Stop with a neighbour-count condition: this step's messages only, in that state.
  const Spec counting{{st(module(kStop), {{1, module(kNeighbourCount, {2, 5})}}),
                       st(module(kPhototaxis), {{0, module(kFixed, {1})}})}};
  Machine m(counting, model);
  sim::Rng rng(1, 1);
  m.reset(rng);
  EXPECT_EQ(m.needs(), sim::kSenseMessages);
  // Attraction somewhere: the message buffer is read through a window, so every state
  // senses messages; a floor condition somewhere: the ground vote, likewise.
  const Spec windows{{st(module(kStop), {{1, module(kFixed, {1})}}),
                      st(module(kAttraction, {2}), {{0, module(kBlackFloor, {1})}})}};
  EXPECT_EQ(Machine(windows, model).needs(), sim::kSenseMessages | sim::kSenseGround);
}

TEST(MachineNeeds, DeviceCountersShowWhatWasNotComputed) {
  const sim::Model model = sim::reference_model();
  const auto peers = peer_pfsms();
  auto counts = [&](const Named& p, sim::Sensing sensing) {
    sim::RunOptions options;
    options.sensing = sensing;
    return sim::run(mission(p.mission), model, machine_factory(p.spec), 3, options).device_counts;
  };
  const long all = 20L * 2500;  // robot-steps
  const sim::DeviceCounts pa1 = counts(peers[0], sim::Sensing::kOnDemand);
  EXPECT_EQ(pa1.light, 0);       // aggregation's PA1 never reads light
  EXPECT_EQ(pa1.messages, all);  // attraction's buffer: every step
  EXPECT_EQ(pa1.ground, all);    // the ground vote: every step
  EXPECT_GT(pa1.proximity, 0);   // attraction reads it, stop does not
  EXPECT_LT(pa1.proximity, all);
  const sim::DeviceCounts pa2 = counts(peers[1], sim::Sensing::kOnDemand);
  EXPECT_EQ(pa2.messages, 0);  // exploration alone: no routing at all
  EXPECT_EQ(pa2.light, 0);
  EXPECT_EQ(pa2.ground, 0);
  EXPECT_EQ(pa2.proximity, all);
  const sim::DeviceCounts pf1 = counts(peers[4], sim::Sensing::kOnDemand);
  EXPECT_EQ(pf1.messages, 0);
  EXPECT_GT(pf1.light, 0);  // phototaxis only
  EXPECT_LT(pf1.light, all / 2);
  const sim::DeviceCounts eager = counts(peers[1], sim::Sensing::kEager);
  EXPECT_EQ(eager.messages, all);
  EXPECT_EQ(eager.light, all);
  EXPECT_EQ(eager.ground, all);
  EXPECT_EQ(eager.proximity, all);
}

}  // namespace
}  // namespace automode::fsm

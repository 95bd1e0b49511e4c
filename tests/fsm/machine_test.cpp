// fsm::Machine (docs/modules.md, "The PFSM"; a seeded transition order): the entry step tests
// nothing, a state lasts at least two steps, enabled transitions are tried in a uniformly random
// order, the new state's behaviour acts from the step after the transition, and runs are
// reproducible.
#include "fsm/machine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "fsm/spec.hpp"
#include "tests/fsm/fsm_fixtures.hpp"

namespace automode::fsm {
namespace {

using namespace automode::fsm::testing;

// Behaviour and condition ids (docs/modules.md).
constexpr int kExploration = 0, kStop = 1, kPhototaxis = 2, kAttraction = 4;
constexpr int kBlackFloor = 0, kWhiteFloor = 2, kNeighbourCount = 3, kFixed = 5;

Transition always(int target) { return {target, {kFixed, {1.0}}}; }
Transition with_probability(int target, double beta) { return {target, {kFixed, {beta}}}; }
State state(int behaviour, std::vector<Transition> transitions = {},
            std::vector<double> params = {}) {
  return {{behaviour, std::move(params)}, std::move(transitions)};
}

const sim::Wheels kStopped{0.0, 0.0};
sim::Wheels straight() { return {vbar(), vbar()}; }

TEST(Machine, EntryStepTestsNothingAndNewBehaviourActsNextStep) {
  // S0 stop --(beta = 1)--> S1 phototaxis (no light: straight).
  const Spec spec{{state(kStop, {always(1)}), state(kPhototaxis)}};
  Machine m(spec, model());
  sim::Rng rng(1, 3);
  m.reset(rng);
  EXPECT_EQ(m.current_state(), 0);
  // Step 1 enters S0: no condition is tested.
  EXPECT_WHEELS(m.step(blank(), rng), kStopped);
  EXPECT_EQ(m.current_state(), 0);
  // Step 2: the transition fires; this step's wheels are still S0's.
  EXPECT_WHEELS(m.step(blank(), rng), kStopped);
  EXPECT_EQ(m.current_state(), 1);
  // Step 3: S1's behaviour acts.
  EXPECT_WHEELS(m.step(blank(), rng), straight());
  EXPECT_EQ(m.current_state(), 1);
}

TEST(Machine, StateWithoutTransitionsStaysForever) {
  const Spec spec{{state(kStop, {always(1)}), state(kPhototaxis)}};
  Machine m(spec, model());
  sim::Rng rng(2, 3);
  m.reset(rng);
  m.step(blank(), rng);
  m.step(blank(), rng);
  for (int k = 0; k < 2000; ++k) {
    EXPECT_WHEELS(m.step(blank(), rng), straight());
    ASSERT_EQ(m.current_state(), 1);
  }
}

TEST(Machine, SingleStateMachineRunsItsBehaviour) {
  const Spec spec{{state(kPhototaxis)}};
  Machine m(spec, model());
  sim::Rng rng(3, 3);
  m.reset(rng);
  for (int k = 0; k < 100; ++k) {
    EXPECT_WHEELS(m.step(blank(), rng), straight());
    EXPECT_EQ(m.current_state(), 0);
  }
}

TEST(Machine, AlwaysFiringTransitionsAlternateEveryTwoSteps) {
  // S0 stop <-> S1 phototaxis, both beta = 1: the state after step k (1-based) is (k / 2) % 2,
  // and the wheels of step k are those of the state before it.
  const Spec spec{{state(kStop, {always(1)}), state(kPhototaxis, {always(0)})}};
  Machine m(spec, model());
  sim::Rng rng(4, 3);
  m.reset(rng);
  int before = 0;
  for (int k = 1; k <= 40; ++k) {
    const sim::Wheels w = m.step(blank(), rng);
    SCOPED_TRACE(::testing::Message() << "step " << k);
    EXPECT_WHEELS(w, before == 0 ? kStopped : straight());
    EXPECT_EQ(m.current_state(), (k / 2) % 2) << "step " << k;
    before = m.current_state();
  }
}

TEST(Machine, EveryStateLastsAtLeastTwoSteps) {
  const Spec spec{{state(kStop, {with_probability(1, 0.6), with_probability(2, 0.6)}),
                   state(kPhototaxis, {with_probability(0, 0.7), with_probability(2, 0.5)}),
                   state(kExploration, {with_probability(0, 0.9)}, {5})}};
  Machine m(spec, model());
  sim::Rng rng(5, 3);
  m.reset(rng);
  int current = 0, length = 0, changes = 0;
  for (int k = 0; k < 20000; ++k) {
    m.step(blank(), rng);
    ++length;
    if (m.current_state() != current) {
      // `length` steps were run in `current`, the last of which fired the transition.
      ASSERT_GE(length, 2) << "step " << k;
      current = m.current_state();
      length = 0;
      ++changes;
    }
  }
  EXPECT_GT(changes, 1000);
}

TEST(Machine, TransitionIsTestedEveryStepAfterEntry) {
  // One fixed-probability transition with beta = 0.25: the number of tests until it fires
  // (the leaving step minus 1) is geometric with mean 1 / beta = 4 and variance 12.
  const Spec spec{{state(kStop, {with_probability(1, 0.25)}), state(kStop)}};
  const int runs = 4000;
  double sum = 0.0;
  int earliest = 1000;
  for (int seed = 0; seed < runs; ++seed) {
    Machine m(spec, model());
    sim::Rng rng(static_cast<std::uint64_t>(seed), 11);
    m.reset(rng);
    int step = 0;
    while (m.current_state() == 0 && step < 1000) {
      m.step(blank(), rng);
      ++step;
    }
    sum += step - 1;
    earliest = std::min(earliest, step);
  }
  EXPECT_EQ(earliest, 2);
  EXPECT_NEAR(sum / runs, 4.0, 4.0 * std::sqrt(12.0 / runs));
}

// The state reached after two steps from S0 whose transitions all fire, over many seeds.
std::vector<int> first_targets(const Spec& spec, int runs) {
  std::vector<int> counts(spec.states.size(), 0);
  for (int seed = 0; seed < runs; ++seed) {
    Machine m(spec, model());
    sim::Rng rng(static_cast<std::uint64_t>(seed), 3);
    m.reset(rng);
    m.step(blank(), rng);
    m.step(blank(), rng);
    ++counts[static_cast<std::size_t>(m.current_state())];
  }
  return counts;
}

TEST(Machine, TwoEnabledTransitionsAreTakenHalfTheTimeEach) {
  const Spec spec{{state(kStop, {always(1), always(2)}), state(kStop), state(kStop)}};
  const int runs = 4000;
  const auto counts = first_targets(spec, runs);
  EXPECT_EQ(counts[0], 0);
  EXPECT_EQ(counts[1] + counts[2], runs);
  // Binomial(runs, 1/2): sd = sqrt(runs / 4) = 31.6; 4 sd.
  EXPECT_NEAR(counts[1], runs / 2.0, 4.0 * std::sqrt(runs * 0.25));
}

TEST(Machine, ThreeEnabledTransitionsAreTakenAThirdOfTheTimeEach) {
  const Spec spec{
      {state(kStop, {always(1), always(2), always(3)}), state(kStop), state(kStop), state(kStop)}};
  const int runs = 6000;
  const auto counts = first_targets(spec, runs);
  EXPECT_EQ(counts[0], 0);
  for (int s = 1; s <= 3; ++s)
    EXPECT_NEAR(counts[static_cast<std::size_t>(s)], runs / 3.0,
                4.0 * std::sqrt(runs * (1.0 / 3.0) * (2.0 / 3.0)))
        << "state " << s;
}

TEST(Machine, FirstTrueConditionFires) {
  // A never-firing transition tried first must not block the one after it.
  const Spec spec{
      {state(kStop, {with_probability(1, 0.0), always(2)}), state(kStop), state(kStop)}};
  const auto counts = first_targets(spec, 500);
  EXPECT_EQ(counts[2], 500);
}

TEST(Machine, EnteringAStateResetsItsBehaviour) {
  // S0 exploration (tau = 100) facing an obstacle <-> S1 stop, both beta = 1. Step 1 detects
  // (straight), step 2 turns and leaves, steps 3-4 stop, step 5 re-enters S0: the pending turn
  // (k - 1 more steps, k >= 2 for 98 % of draws) is dropped, so it detects again (straight).
  const Spec spec{{state(kExploration, {always(1)}, {100}), state(kStop, {always(0)})}};
  const sim::Readings front = with_proximity({{0, 0.5}});
  const sim::Wheels turn_right{vbar(), -vbar()};
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    Machine m(spec, model());
    sim::Rng rng(seed, 3);
    m.reset(rng);
    EXPECT_WHEELS(m.step(front, rng), straight());
    EXPECT_WHEELS(m.step(front, rng), turn_right);
    EXPECT_WHEELS(m.step(front, rng), kStopped);
    EXPECT_WHEELS(m.step(front, rng), kStopped);
    ASSERT_EQ(m.current_state(), 0);
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    EXPECT_WHEELS(m.step(front, rng), straight());
    EXPECT_WHEELS(m.step(front, rng), turn_right);
  }
}

TEST(Machine, ConditionsReadThisStepsData) {
  // S0 stop --(white floor, beta = 1)--> S1: fires on the first tested step where the voted
  // floor is white (more than 10 of the last 15 values: from the 4th white step on).
  const Spec spec{{state(kStop, {{1, {kWhiteFloor, {1.0}}}}), state(kStop)}};
  Machine m(spec, model());
  sim::Rng rng(6, 3);
  m.reset(rng);
  sim::Readings white = blank();
  white.ground = {1.0, 1.0, 1.0};
  for (int k = 1; k <= 3; ++k) {
    m.step(white, rng);
    EXPECT_EQ(m.current_state(), 0) << "step " << k;
  }
  m.step(white, rng);
  EXPECT_EQ(m.current_state(), 1);
}

TEST(Machine, ResetRestartsInTheInitialState) {
  const Spec spec{{state(kStop, {always(1)}), state(kPhototaxis)}};
  Machine m(spec, model());
  sim::Rng rng(7, 3);
  m.reset(rng);
  for (int k = 0; k < 5; ++k) m.step(blank(), rng);
  ASSERT_EQ(m.current_state(), 1);
  m.reset(rng);
  EXPECT_EQ(m.current_state(), 0);
  EXPECT_WHEELS(m.step(blank(), rng), kStopped);
  EXPECT_EQ(m.current_state(), 0);  // the entry step again tests nothing
  m.step(blank(), rng);
  EXPECT_EQ(m.current_state(), 1);
}

// A varied stream of readings: obstacles, light, floors and neighbours changing with the step.
sim::Readings varied(int step, std::vector<sim::RabMessage>& storage) {
  sim::Readings r = blank();
  if (step % 7 < 3) r.proximity[static_cast<std::size_t>(step % 8)] = 0.4;
  if (step % 11 < 5) r.light[static_cast<std::size_t>((step / 3) % 8)] = 0.7;
  const double g = (step / 20) % 3 == 0 ? 0.0 : ((step / 20) % 3 == 1 ? 0.5 : 1.0);
  r.ground = {g, g, g};
  storage.clear();
  for (int k = 0; k < (step / 5) % 4; ++k)
    storage.push_back({k + 1, 5.0 + 3.0 * k + step % 13, -2.5 + 1.7 * k + 0.1 * (step % 9)});
  r.messages = storage;
  return r;
}

struct Trace {
  std::vector<int> states;
  std::vector<double> wheels;
};

Trace trace(const Spec& spec, std::uint64_t seed, int steps) {
  // Through the sim::Controller interface, as the simulator drives it.
  std::unique_ptr<sim::Controller> c = machine_factory(spec)(0, model());
  const auto* m = dynamic_cast<const Machine*>(c.get());
  sim::Rng rng(seed, 3);
  c->reset(rng);
  Trace t;
  std::vector<sim::RabMessage> storage;
  for (int k = 0; k < steps; ++k) {
    const sim::Wheels w = c->step(varied(k, storage), rng);
    t.states.push_back(m->current_state());
    t.wheels.push_back(w.left);
    t.wheels.push_back(w.right);
  }
  return t;
}

TEST(Machine, SameSeedSameRun) {
  const Spec spec{
      {state(kExploration, {{1, {kBlackFloor, {0.4}}}, with_probability(2, 0.1)}, {17}),
       state(kAttraction, {{0, {kNeighbourCount, {2, 3.5}}}, with_probability(2, 0.2)}, {2.7}),
       state(kPhototaxis, {with_probability(0, 0.15), {1, {kWhiteFloor, {0.6}}}})}};
  const Trace a = trace(spec, 42, 3000);
  const Trace b = trace(spec, 42, 3000);
  EXPECT_EQ(a.states, b.states);
  EXPECT_EQ(a.wheels, b.wheels);
  int visited = 0;
  for (int s = 0; s < 3; ++s) visited += std::count(a.states.begin(), a.states.end(), s) > 0;
  EXPECT_EQ(visited, 3);
  // Another seed gives another run.
  EXPECT_NE(trace(spec, 43, 3000).states, a.states);
}

}  // namespace
}  // namespace automode::fsm

// Determinism (docs/determinism.md): a seed gives bit-identical runs, on every run and thread
// count; different seeds give different runs; switched-off noise draws nothing.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "sim/wanderer.hpp"
#include "sim/world.hpp"
#include "tests/support/scenes.hpp"

namespace automode::sim {
namespace {

bool same_bits(const Pose& a, const Pose& b) { return std::memcmp(&a, &b, sizeof(Pose)) == 0; }

// Number of (tick, robot) entries whose poses differ in any bit; traces of equal shape.
long differing_poses(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.trace.size(), b.trace.size());
  long differ = 0;
  for (std::size_t t = 0; t < std::min(a.trace.size(), b.trace.size()); ++t) {
    EXPECT_EQ(a.trace[t].size(), b.trace[t].size());
    for (std::size_t i = 0; i < std::min(a.trace[t].size(), b.trace[t].size()); ++i) {
      differ += !same_bits(a.trace[t][i], b.trace[t][i]);
    }
  }
  return differ;
}

struct Setup {
  const char* mission;
  PhysicsEngine engine;
  double duration;  // s; Bullet runs are shortened to keep the suite fast
};

void PrintTo(const Setup& s, std::ostream* os) {
  *os << s.mission << " on " << (s.engine == PhysicsEngine::kPlanar ? "planar" : "Bullet")
      << " physics, " << s.duration << " s";
}

class Determinism : public ::testing::TestWithParam<Setup> {
 protected:
  Determinism()
      : mission_(testing::mission(GetParam().mission)),
        model_(testing::with_engine(testing::reference_model(), GetParam().engine)) {
    mission_.duration = GetParam().duration;
  }
  RunResult run_once(std::uint32_t seed, bool profile = false) const {
    RunOptions options;
    options.trace = true;
    options.profile = profile;
    return run(mission_, model_, wanderer_factory(), seed, options);
  }
  Mission mission_;
  Model model_;
};

std::string setup_name(const ::testing::TestParamInfo<Setup>& info) {
  std::string name = info.param.mission;
  name += info.param.engine == PhysicsEngine::kPlanar ? "Planar" : "Bullet";
  return name;
}

TEST_P(Determinism, SameSeedGivesBitIdenticalTraces) {
  const RunResult a = run_once(42), b = run_once(42);
  ASSERT_EQ(a.trace.size(), static_cast<std::size_t>(std::llround(mission_.duration / 0.1)) + 1);
  EXPECT_EQ(differing_poses(a, b), 0);
  EXPECT_EQ(std::memcmp(&a.score, &b.score, sizeof(double)), 0);
  // The robots did move.
  EXPECT_FALSE(same_bits(a.trace.front()[0], a.trace.back()[0]));
}

TEST_P(Determinism, ProfilingChangesNothing) {
  EXPECT_EQ(differing_poses(run_once(42), run_once(42, true)), 0);
}

TEST_P(Determinism, TwoThreadsAtOnceGiveTheSerialTrace) {
  const RunResult serial = run_once(42);
  RunResult on_a, on_b;
  std::thread ta([&] { on_a = run_once(42); });
  std::thread tb([&] { on_b = run_once(42); });
  ta.join();
  tb.join();
  EXPECT_EQ(differing_poses(serial, on_a), 0);
  EXPECT_EQ(differing_poses(serial, on_b), 0);
}

TEST_P(Determinism, DifferentSeedsDiffer) {
  const RunResult a = run_once(42), b = run_once(43);
  const auto& fa = a.trace.back();
  const auto& fb = b.trace.back();
  int differ = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) differ += !same_bits(fa[i], fb[i]);
  EXPECT_EQ(differ, static_cast<int>(fa.size()));
  EXPECT_NE(testing::hash_poses(fa), testing::hash_poses(fb));
}

// Box2D's cross-thread check: the hash of all final poses of a fixed seed, on 1, 2 and 5
// threads (the seeds dealt round-robin, each thread's runs interleaved with the others').
TEST_P(Determinism, FinalPoseHashIsTheSameOnOneTwoAndFiveThreads) {
  const std::vector<std::uint32_t> seeds = {1, 2, 3, 4, 5, 6};
  std::vector<std::uint64_t> one(seeds.size());
  for (std::size_t k = 0; k < seeds.size(); ++k)
    one[k] = testing::hash_poses(run_once(seeds[k]).trace.back());
  for (std::size_t threads : {2u, 5u}) {
    std::vector<std::uint64_t> many(seeds.size());
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        for (std::size_t k = t; k < seeds.size(); k += threads)
          many[k] = testing::hash_poses(run_once(seeds[k]).trace.back());
      });
    }
    for (std::thread& th : pool) th.join();
    EXPECT_EQ(one, many) << threads << " threads";
  }
  // The hash sees every bit: distinct seeds hash apart.
  EXPECT_NE(one[0], one[1]);
  RecordProperty("hash_seed_1", std::to_string(one[0]));
}

INSTANTIATE_TEST_SUITE_P(Runs, Determinism,
                         ::testing::Values(Setup{"aggregation", PhysicsEngine::kPlanar, 250.0},
                                           Setup{"foraging", PhysicsEngine::kPlanar, 250.0},
                                           Setup{"aggregation", PhysicsEngine::kBullet, 25.0}),
                         setup_name);

TEST(NoiseStreams, SwitchedOffNoiseDrawsNothing) {
  // Every device sensed and a wheel command, all with their noise switched off.
  testing::Scene s(testing::mission("foraging"), testing::reference_model(),
                   {{0.0, 0.0, -kPi / 2}, {0.05, -0.1, 0.0}}, testing::quiet(), 9);
  s->route_messages();
  s.sense(0);
  s->command(0, {0.1, 0.1});
  s->physics_step();
  Rng fresh = Rng::for_stream(9, StreamKind::kRobot, 0);
  EXPECT_EQ(s->robot_rng(0).next_u32(), fresh.next_u32());
}

TEST(NoiseStreams, ZeroWheelNoiseInTheModelDrawsNothing) {
  Model model = testing::reference_model();
  model.wheel_noise = 0.0;
  const Mission m = testing::mission("aggregation");
  World w(m, model, 9);  // every Noise switch on
  w.command(3, {0.1, 0.1});
  Rng fresh = Rng::for_stream(9, StreamKind::kRobot, 3);
  EXPECT_EQ(w.robot_rng(3).next_u32(), fresh.next_u32());
}

TEST(NoiseStreams, RobotStreamsAreIndependent) {
  // Robot 1's noise does not shift when robot 0 draws more.
  const Model model = testing::reference_model();
  const Mission m = testing::mission("foraging");
  World a(m, model, 4), b(m, model, 4);
  Readings r;
  for (int k = 0; k < 5; ++k) b.sense(0, r);
  Readings ra, rb;
  a.sense(1, ra);
  b.sense(1, rb);
  EXPECT_EQ(ra.proximity, rb.proximity);
  EXPECT_EQ(ra.light, rb.light);
  EXPECT_EQ(ra.ground, rb.ground);
}

}  // namespace
}  // namespace automode::sim

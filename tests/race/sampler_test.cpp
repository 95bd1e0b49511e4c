// race/sampler: uniform sampling on grammar/vanilla.txt and small spaces; the models and the
// soft restart (docs/race.md, "Sampling").
#include "race/sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "race/error.hpp"
#include "race/parameters.hpp"

namespace automode::race {
namespace {

const std::string kVanilla = std::string(AUTOMODE_SOURCE_DIR) + "/grammar/vanilla.txt";

TEST(UniformSampling, VanillaFrequenciesRangesAndConditions) {
  const ParameterSpace space = read_parameters(kVanilla, 2);
  const Forbidden none;
  Random rng(5);
  const int n = 8000;
  std::map<double, int> states;
  std::map<std::string, int> s0;
  const std::size_t p_states = *space.find("NumStates"), p_s0 = *space.find("S0"),
                    p_rwm = *space.find("RWM0"), p_n0x0 = *space.find("N0x0"),
                    p_p0x0 = *space.find("P0x0");
  int rwm_low = 0, rwm_high = 0, rwm_active = 0;
  for (int k = 0; k < n; ++k) {
    const Configuration c = sample_uniform(space, none, rng);
    for (std::size_t p = 0; p < space.size(); ++p) {
      // NA exactly where the condition is false (or a dependent domain is NA).
      ASSERT_EQ(c[p].na, !space.is_active(c, p) || (space[p].is_numeric() &&
                                                    space.domain(c, p).na))
          << space[p].name;
      if (c[p].na || !space[p].is_numeric()) continue;
      const Domain d = space.domain(c, p);
      ASSERT_GE(c[p].number, d.lower) << space[p].name;
      ASSERT_LE(c[p].number, d.upper) << space[p].name;
      if (space[p].type == ParameterType::kInteger) {
        ASSERT_EQ(c[p].number, std::floor(c[p].number));
      }
      if (space[p].type == ParameterType::kReal) {
        ASSERT_NEAR(c[p].number * 100, std::round(c[p].number * 100), 1e-6);
      }
    }
    ++states[c[p_states].number];
    ++s0[c[p_s0].string];
    if (!c[p_rwm].na) {
      ++rwm_active;
      ASSERT_EQ(c[p_s0].string, "0");
      if (c[p_rwm].number == 1) ++rwm_low;
      if (c[p_rwm].number == 100) ++rwm_high;
    } else {
      ASSERT_NE(c[p_s0].string, "0");
    }
    if (!c[p_n0x0].na) {
      ASSERT_LE(c[p_n0x0].number, c[p_states].number - 2);
    }
    (void)p_p0x0;
  }
  ASSERT_EQ(states.size(), 4u);
  for (auto [v, count] : states) EXPECT_NEAR(count / double(n), 0.25, 0.015) << v;
  ASSERT_EQ(s0.size(), 6u);
  for (auto [v, count] : s0) EXPECT_NEAR(count / double(n), 1.0 / 6.0, 0.015) << v;
  EXPECT_NEAR(rwm_active / double(n), 1.0 / 6.0, 0.015);
  // Both ends of an integer range are reachable (hi + 1 maps to hi; each about 1 %).
  EXPECT_GT(rwm_low, 5);
  EXPECT_GT(rwm_high, 5);
}

// A parameter whose condition holds but whose dependent domain names an inactive parameter:
// irace 3.5's sampleUniform gives it NA (getDependentBound returns NA when a parameter its
// domain depends on is NA, and sample_unif returns NA for an NA domain), while its
// readConfigurationsFile refuses NA for a parameter whose condition holds. Both sides follow
// irace here, so such a sample cannot be written out and read back (docs/fuzzing.md).
TEST(UniformSampling, DependentDomainOnAnInactiveParameterIsNAAsIrace) {
  const ParameterSpace space = parse_parameters(
      "algo \"--algo \" c (as, mmas)\n"
      "ants \"--ants \" i (2, 10) | algo == \"as\"\n"
      "top  \"--top \"  i (0, \"ants - 1\") | algo == \"mmas\"\n",
      "dependent.txt");
  const std::size_t algo = *space.find("algo"), ants = *space.find("ants"),
                    top = *space.find("top");
  Random rng(11);
  int mmas = 0;
  for (int k = 0; k < 200; ++k) {
    const Configuration c = sample_uniform(space, Forbidden{}, rng);
    if (c[algo].string != "mmas") continue;
    ++mmas;
    EXPECT_TRUE(space.is_active(c, top));
    EXPECT_TRUE(c[ants].na);
    EXPECT_TRUE(c[top].na);
  }
  EXPECT_GT(mmas, 50);
  try {
    parse_configurations("algo ants top\nmmas NA NA\n", "c.txt", space);
    ADD_FAILURE() << "an active parameter with NA was accepted";
  } catch (const RaceError& e) {
    EXPECT_EQ(std::string(e.what()), "c.txt:2: parameter 'top' is active but its value is NA");
  }
}

TEST(UniformSampling, LogScalesIntegersAndFixed) {
  const ParameterSpace space = parse_parameters(
      "z \"--z \" r,log (0.001, 10)\n"
      "k \"--k \" i (1, 3)\n"
      "m \"--m \" i,log (1, 100)\n"
      "f \"--f \" c (only)\n",
      "test.txt", 4);
  Random rng(3);
  int below = 0, m_small = 0;
  std::map<double, int> ks;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Configuration c = sample_uniform(space, {}, rng);
    if (c[0].number < 0.1) ++below;
    ++ks[c[1].number];
    if (c[2].number < 10) ++m_small;
    EXPECT_EQ(c[3].string, "only");
    ASSERT_GE(c[2].number, 1);
    ASSERT_LE(c[2].number, 100);
  }
  EXPECT_NEAR(below / double(n), 0.5, 0.02);
  for (auto [v, count] : ks) EXPECT_NEAR(count / double(n), 1.0 / 3.0, 0.02) << v;
  // floor(exp(U(ln 1, ln 101))) < 10  <=>  U < ln 10 / ln 101
  EXPECT_NEAR(m_small / double(n), std::log(10.0) / std::log(101.0), 0.02);
}

TEST(UniformSampling, ForbiddenIsResampledThenFails) {
  const ParameterSpace space = parse_parameters("a \"--a \" c (x, y)\n", "t.txt", 4);
  const Forbidden no_x = parse_forbidden("a == \"x\"\n", "f.txt", space);
  Random rng(1);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(sample_uniform(space, no_x, rng)[0].string, "y");
  const Forbidden all = parse_forbidden("a == \"x\"\na == \"y\"\n", "f.txt", space);
  try {
    sample_uniform(space, all, rng);
    FAIL();
  } catch (const RaceError& e) {
    EXPECT_NE(std::string(e.what()).find("irace tried 100 times"), std::string::npos);
  }
}

TEST(Model, SamplesAroundTheEliteAndShrinks) {
  const ParameterSpace space = parse_parameters(
      "x \"--x \" r (0, 10)\n"
      "c \"--c \" c (a, b, c, d)\n"
      "o \"--o \" o (l1, l2, l3, l4, l5)\n",
      "t.txt", 4);
  Random rng(2);
  Candidate elite{1, 0, space.empty_configuration()};
  elite.configuration[0] = Scalar{false, 7.0, ""};
  elite.configuration[1] = Scalar{true, 0, ""};
  elite.configuration[1] = Scalar{false, 0, "b"};
  elite.configuration[2] = Scalar{false, 0, "l2"};
  Model model(space, true);
  model.set_elites({&elite});
  EXPECT_DOUBLE_EQ(model.models().at(1).sd[0], 5.0);
  EXPECT_DOUBLE_EQ(model.models().at(1).sd[2], 2.0);
  // Iteration 3 of 4 with 10 new configurations.
  model.update(3, 4, 10, {&elite});
  const ElitesModel& m = model.models().at(1);
  EXPECT_NEAR(m.sd[0], 5.0 * std::pow(0.1, 1.0 / 3.0), 1e-12);
  double sum = 0;
  for (double p : m.probabilities[1]) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_GT(m.probabilities[1][1], m.probabilities[1][0]);
  double mean = 0;
  int b = 0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const Candidate c = model.sample({&elite}, {}, rng);
    EXPECT_EQ(c.parent, 1);
    ASSERT_GE(c.configuration[0].number, 0);
    ASSERT_LE(c.configuration[0].number, 10);
    mean += c.configuration[0].number / n;
    if (c.configuration[1].string == "b") ++b;
  }
  EXPECT_NEAR(b / double(n), m.probabilities[1][1], 0.03);
  EXPECT_GT(mean, 5.5);  // pulled towards the elite's 7
}

TEST(Model, SoftRestartDetectsCopiesAndWidens) {
  const ParameterSpace space = parse_parameters("x \"--x \" r (0, 10)\ny \"--y \" c (a, b)\n",
                                                "t.txt", 4);
  Candidate elite{1, 0, space.empty_configuration()};
  elite.configuration[0] = Scalar{false, 7.0, ""};
  elite.configuration[1] = Scalar{false, 0, "a"};
  Model model(space, true);
  model.set_elites({&elite});
  model.update(2, 4, 10, {&elite});
  for (int k = 0; k < 5; ++k) model.update(2, 4, 10, {&elite});
  const double sd_before = model.models().at(1).sd[0];
  std::vector<Candidate> fresh{{0, 1, elite.configuration}};
  fresh[0].configuration[0].number = 7.00001;  // within 1e-4 of the range
  EXPECT_TRUE(model.soft_restart({&elite}, fresh, 10, 1e-4));
  EXPECT_GT(model.models().at(1).sd[0], sd_before);
  fresh[0].configuration[0].number = 8.0;
  EXPECT_FALSE(model.soft_restart({&elite}, fresh, 10, 1e-4));
}

}  // namespace
}  // namespace automode::race

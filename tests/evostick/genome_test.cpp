#include "evostick/genome.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

#include "sim/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::evostick {
namespace {

// `name` in the running test's own fresh folder (tests/support/temp_dir.hpp).
std::string temp_path(const std::string& name) { return testing::test_dir().file(name); }

std::string message_of(const std::string& text) {
  try {
    parse_genome(text, "g.txt");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string numbers(int count, const std::string& value = "0.5") {
  std::string s;
  for (int k = 0; k < count; ++k) s += (k ? " " : "") + value;
  return s + "\n";
}

TEST(Genome, FormatIsOneLineOfFiftyShortestNumbers) {
  Genome g{};
  g[0] = -0.0;
  g[1] = 0.1;
  g[2] = -5.0;
  g[3] = 1.0 / 3.0;
  g[49] = 5.0;
  const std::string line = format_genome(g);
  EXPECT_EQ(line.substr(0, 31), "0 0.1 -5 0.3333333333333333 0 0");
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);
  EXPECT_EQ(std::count(line.begin(), line.end(), ' '), 49);
  EXPECT_EQ(line.substr(line.size() - 3), " 5\n");
}

TEST(Genome, ParseReadsBackWhatFormatWrites) {
  sim::Rng rng(5, 7);
  for (int trial = 0; trial < 20; ++trial) {
    const Genome g = random_genome(rng);
    for (double w : g) {
      EXPECT_GE(w, -5.0);
      EXPECT_LT(w, 5.0);
    }
    EXPECT_EQ(parse_genome(format_genome(g), "x"), g);
  }
  // Any whitespace separates; decimal and exponent forms, a minus (no '+': docs/numbers.md).
  std::string text = "1 -2.5e0\t0.25\r\n5 -5 1e-3";
  for (int k = 6; k < 50; ++k) text += " 0";
  const Genome g = parse_genome(text, "x");
  EXPECT_EQ(g[0], 1.0);
  EXPECT_EQ(g[1], -2.5);
  EXPECT_EQ(g[2], 0.25);
  EXPECT_EQ(g[3], 5.0);
  EXPECT_EQ(g[4], -5.0);
  EXPECT_EQ(g[5], 0.001);
}

TEST(Genome, WrongCountIsAnErrorGivingTheCount) {
  EXPECT_EQ(message_of(numbers(49)), "g.txt: expected 50 weights (one line of numbers), found 49");
  EXPECT_EQ(message_of(numbers(51)), "g.txt: expected 50 weights (one line of numbers), found 51");
  EXPECT_EQ(message_of(""), "g.txt: expected 50 weights (one line of numbers), found 0");
  EXPECT_EQ(message_of(numbers(50) + numbers(50)),
            "g.txt: expected 50 weights (one line of numbers), found 100");
}

TEST(Genome, NonNumbersAndOutOfRangeAreErrorsNamingTheWeight) {
  std::string text = numbers(50);
  text.replace(4 * 3, 3, "abc");  // weight 3
  EXPECT_EQ(message_of(text), "g.txt: weight 3: \"abc\" is not a number");
  for (const std::string bad : {"nan", "inf", "-inf", "1,5", "0x1p1", "--1", "+-1", "1e", "+"}) {
    EXPECT_EQ(message_of(numbers(49) + bad), "g.txt: weight 49: \"" + bad + "\" is not a number");
  }
  EXPECT_EQ(message_of(numbers(49) + "5.0001"), "g.txt: weight 49: 5.0001 out of range [-5, 5]");
  EXPECT_EQ(message_of("-7 " + numbers(49)), "g.txt: weight 0: -7 out of range [-5, 5]");
  EXPECT_EQ(message_of(numbers(50, "5")), "");
  EXPECT_EQ(message_of(numbers(50, "-5")), "");
}

TEST(Genome, WriteIsAtomicAndReadChecksTheFile) {
  const std::string path = temp_path("g.txt");
  sim::Rng rng(9, 9);
  const Genome g = random_genome(rng);
  write_genome(path, g);
  EXPECT_EQ(read_genome(path), g);
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
  std::ifstream in(path);
  std::string line, extra;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_FALSE(std::getline(in, extra));
  std::remove(path.c_str());
  try {
    read_genome(path);
    FAIL() << "no error for a missing file";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot read genome file (no such file)");
  }
  EXPECT_THROW(write_genome("/nonexistent-dir/g.txt", g), Error);
}

TEST(Genome, ParseWeightNamesWhatItReads) {
  EXPECT_EQ(parse_weight("-4.5", "--w3"), -4.5);
  try {
    parse_weight("9", "--w3");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "--w3: 9 out of range [-5, 5]");
  }
}

}  // namespace
}  // namespace automode::evostick

#include "evostick/irace_parameters.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "race/parameters.hpp"
#include "sim/error.hpp"

namespace automode::evostick {
namespace {

std::vector<std::string> split(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// "<prefix>K<suffix>" (built by appending: GCC 12 warns falsely on chained operator+).
std::string named(const char* prefix, std::size_t k, const char* suffix = "") {
  std::string s = prefix;
  s += std::to_string(k);
  s += suffix;
  return s;
}

std::vector<std::string> all_weights(double value = 0.5) {
  std::vector<std::string> tokens;
  for (std::size_t k = 0; k < kWeights; ++k) {
    tokens.push_back(named("--w", k));
    tokens.push_back(format_weight(value));
  }
  return tokens;
}

std::string message_of(const std::vector<std::string>& tokens) {
  try {
    parse_weight_options(tokens);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(EvostickIraceParameters, CheckedInFileIsCurrent) {
  std::ifstream file(AUTOMODE_SOURCE_DIR "/evostick/evostick.txt");
  ASSERT_TRUE(file) << "missing evostick/evostick.txt";
  std::stringstream content;
  content << file.rdbuf();
  EXPECT_EQ(content.str(), irace_parameters())
      << "regenerate evostick/evostick.txt with `automode evostick grammar --output "
         "evostick/evostick.txt`";
}

TEST(EvostickIraceParameters, IraceReadsFiftyRealWeightsInTheirRange) {
  const race::ParameterSpace space = race::parse_parameters(irace_parameters(), "evostick.txt");
  ASSERT_EQ(space.size(), kWeights);
  for (std::size_t k = 0; k < kWeights; ++k) {
    const race::Parameter& p = space[k];
    EXPECT_EQ(p.name, named("w", k));
    EXPECT_EQ(p.label, named("--w", k, " "));
    EXPECT_EQ(p.type, race::ParameterType::kReal);
    EXPECT_EQ(p.lower.value, -5.0);
    EXPECT_EQ(p.upper.value, 5.0);
    EXPECT_FALSE(p.condition.has_value());
  }
  EXPECT_EQ(space.dimension(), kWeights);
}

TEST(EvostickIraceParameters, TargetRunnerReadsTheCommandLinesIraceBuilds) {
  const race::ParameterSpace space = race::parse_parameters(irace_parameters(), "evostick.txt");
  race::Configuration config = space.empty_configuration();
  Genome expected{};
  for (std::size_t k = 0; k < kWeights; ++k) {
    // irace prints reals with `digits` (4) decimals at most.
    expected[k] = static_cast<double>(static_cast<int>(k) * 2001 % 100001 - 50000) / 10000.0;
    config[k].na = false;
    config[k].number = expected[k];
  }
  const Genome g = parse_weight_options(split(space.command_line(config)));
  for (std::size_t k = 0; k < kWeights; ++k) EXPECT_DOUBLE_EQ(g[k], expected[k]) << k;
}

TEST(EvostickIraceParameters, WeightOptionsInAnyOrder) {
  std::vector<std::string> tokens;
  for (std::size_t k = kWeights; k-- > 0;) {
    tokens.push_back(named("--w", k));
    tokens.push_back(format_weight(static_cast<double>(k) / 10.0 - 2.5));
  }
  const Genome g = parse_weight_options(tokens);
  for (std::size_t k = 0; k < kWeights; ++k)
    EXPECT_DOUBLE_EQ(g[k], static_cast<double>(k) / 10.0 - 2.5);
}

TEST(EvostickIraceParameters, BadWeightOptionsNameTheWeight) {
  std::vector<std::string> t = all_weights();
  t.erase(t.begin() + 14, t.begin() + 16);  // --w7
  EXPECT_EQ(message_of(t), "--w7: missing (every weight --w0 ... --w49 is required)");
  t = all_weights();
  t.push_back("--w3");
  t.push_back("1");
  EXPECT_EQ(message_of(t), "--w3: given twice");
  t = all_weights();
  t[2 * 12 + 1] = "5.5";
  EXPECT_EQ(message_of(t), "--w12: 5.5 out of range [-5, 5]");
  t[2 * 12 + 1] = "x";
  EXPECT_EQ(message_of(t), "--w12: \"x\" is not a number");
  t = all_weights();
  t.push_back("--w50");
  t.push_back("1");
  EXPECT_EQ(message_of(t), "--w50: no such weight (the weights are --w0 ... --w49)");
  t = all_weights();
  t.push_back("--nstates");
  EXPECT_EQ(message_of(t), "unknown token \"--nstates\" (expected the weights --w0 X ... --w49 X)");
  t = all_weights();
  t.pop_back();
  EXPECT_EQ(message_of(t), "--w49: missing value");
  EXPECT_EQ(message_of({}), "--w0: missing (every weight --w0 ... --w49 is required)");
  for (const char* bad : {"--w", "--w01", "--w-1", "--w+1", "--wx", "-w1", "w1"})
    EXPECT_NE(message_of({bad, "1"}).find("unknown token"), std::string::npos) << bad;
  EXPECT_EQ(message_of({"--w99999999999999999999", "1"}),
            "--w99999999999999999999: no such weight (the weights are --w0 ... --w49)");
}

}  // namespace
}  // namespace automode::evostick
